# Deployment tests (issue 7): systemd notification protocol of every service, the install
# layout, systemd-analyze verify of the installed unit files, and separate hosts.

shipauto_test(systemd_notify_test integration SOURCES systemd_notify_test.cpp
              TIMEOUT 60)

# Installs the build tree (`cmake --install`) into temporary DESTDIRs: needs every
# installed program built first, as `make test` does.
shipauto_test(install_test integration SOURCES install_test.cpp TIMEOUT 120)
target_compile_definitions(install_test PRIVATE SHIPAUTO_CMAKE_COMMAND="${CMAKE_COMMAND}")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.cpp AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/netns_hosts.cpp)
  shipauto_test(netns_test integration SOURCES netns_test.cpp netns_hosts.cpp
                LIBS cli_lib TIMEOUT 300)
endif()
