# The services under a real systemd (issue 17): tests/systemd/systemd_test.sh boots a Debian 12
# container with systemd-nspawn, installs this build tree into it as deploy/README.md says
# (cmake --install, systemd-sysusers, systemctl enable/start) and checks start-up, the data
# flow to participants on the host, the watchdog, restarts, a broken file, stopping, the
# hardening scores and the discovery-server unit. Label `systemd`; needs root (skipped
# otherwise). The rootfs is cached under /var/cache/shipauto-test (SHIPAUTO_ROOTFS_CACHE).

# A host participant (UDP only) printing every sample it gets, with monotonic times and writer GUIDs.
add_executable(shipauto_systemd_probe systemd_probe.cpp)
target_link_libraries(shipauto_systemd_probe PRIVATE shipauto_dds shipauto_runtime shipauto_idl shipauto_warnings)

add_test(NAME systemd_boot
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_test.sh --build ${CMAKE_BINARY_DIR}
                 --probe $<TARGET_FILE:shipauto_systemd_probe> --cyclone $<TARGET_FILE:shipauto_cyclone_interop>)
# 77: not root, or no systemd-nspawn/mmdebstrap (the script says which).
# RUN_SERIAL: it checks start-up and stop times, so no other test shares the cores with it.
set_tests_properties(systemd_boot PROPERTIES LABELS systemd TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
