# Installation layout for running shipauto under systemd (deploy/README.md):
#
#   <prefix>/<bindir>/shipauto-*                 the programs (shipauto_service() in the top level)
#   /etc/shipauto/*.yaml                         one configuration per service, always /etc
#                                                (absolute: DESTDIR applies, the prefix does not)
#   <prefix>/<SHIPAUTO_SYSTEMD_UNIT_DIR>/        shipauto-<service>.service, shipauto.target,
#                                                shipauto-discovery-server.service
#   <prefix>/<SHIPAUTO_SYSUSERS_DIR>/shipauto.conf   the system user `shipauto`
#
# The unit files are configured at install time, not at configure time, so that ExecStart
# names the bindir of the prefix actually installed to (`cmake --install B --prefix /usr`
# overrides CMAKE_INSTALL_PREFIX after configuration).

set(SHIPAUTO_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
    "systemd system unit directory, relative to the install prefix or absolute")
set(SHIPAUTO_SYSUSERS_DIR "lib/sysusers.d" CACHE STRING
    "sysusers.d directory, relative to the install prefix or absolute")
set(SHIPAUTO_CONFIG_INSTALL_DIR "/etc/shipauto" CACHE PATH
    "where the services' configuration files are installed and read by the unit files")
# Fast DDS's discovery server comes from its package, not from our prefix.
find_program(SHIPAUTO_FAST_DISCOVERY_SERVER fast-discovery-server PATHS /usr/bin NO_CACHE)
if(NOT SHIPAUTO_FAST_DISCOVERY_SERVER)
  set(SHIPAUTO_FAST_DISCOVERY_SERVER /usr/bin/fast-discovery-server)
endif()

# Configuration files: the services' demo files, except the recorder's, which writes under
# its state directory when installed.
install(FILES
          ${PROJECT_SOURCE_DIR}/config/simulator.yaml
          ${PROJECT_SOURCE_DIR}/config/wave_estimator.yaml
          ${PROJECT_SOURCE_DIR}/config/stability_monitor.yaml
          ${PROJECT_SOURCE_DIR}/config/return_planner.yaml
          ${PROJECT_SOURCE_DIR}/config/web.yaml
          etc/recorder.yaml
          etc/discovery-server.env
        DESTINATION ${SHIPAUTO_CONFIG_INSTALL_DIR})

set(_units
    shipauto-simulator.service
    shipauto-wave-estimator.service
    shipauto-stability-monitor.service
    shipauto-return-planner.service
    shipauto-recorder.service
    shipauto-web.service
    shipauto-discovery-server.service
    shipauto.target)
set(_unit_build_dir ${CMAKE_CURRENT_BINARY_DIR}/systemd)
set(_unit_outputs)
foreach(unit IN LISTS _units)
  list(APPEND _unit_outputs ${_unit_build_dir}/${unit})
endforeach()

install(CODE "
  # Runs in cmake_install.cmake: CMAKE_INSTALL_PREFIX is the prefix of this installation.
  set(SHIPAUTO_BINDIR [[${CMAKE_INSTALL_BINDIR}]])
  if(NOT IS_ABSOLUTE \"\${SHIPAUTO_BINDIR}\")
    set(SHIPAUTO_BINDIR \"\${CMAKE_INSTALL_PREFIX}/\${SHIPAUTO_BINDIR}\")
  endif()
  cmake_path(NORMAL_PATH SHIPAUTO_BINDIR)
  set(SHIPAUTO_CONFDIR [[${SHIPAUTO_CONFIG_INSTALL_DIR}]])
  set(SHIPAUTO_FAST_DISCOVERY_SERVER [[${SHIPAUTO_FAST_DISCOVERY_SERVER}]])
  foreach(unit IN ITEMS ${_units})
    configure_file(\"${CMAKE_CURRENT_SOURCE_DIR}/systemd/\${unit}.in\" \"${_unit_build_dir}/\${unit}\" @ONLY)
  endforeach()
  message(STATUS \"shipauto unit files: ExecStart in \${SHIPAUTO_BINDIR}, configuration in \${SHIPAUTO_CONFDIR}\")
")
install(FILES ${_unit_outputs} DESTINATION ${SHIPAUTO_SYSTEMD_UNIT_DIR})
install(FILES systemd/shipauto.sysusers.conf DESTINATION ${SHIPAUTO_SYSUSERS_DIR} RENAME shipauto.conf)
