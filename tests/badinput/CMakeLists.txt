# Bad input to every program (issue 8, label badinput): the real `shipauto` and service
# binaries run as subprocesses (each with a timeout), so they must be built first, as
# `make test` does. One ctest entry per table row of cli_badinput_test.cpp.
shipauto_test(cli_badinput_test badinput SOURCES cli_badinput_test.cpp LIBS recorder_storage TIMEOUT 60)
add_dependencies(cli_badinput_test shipauto shipauto-simulator shipauto-wave-estimator shipauto-stability-monitor
                 shipauto-return-planner shipauto-recorder shipauto-web)

# Bad samples over real DDS to every service that reads samples (issue 8): the services as
# processes, Fast DDS writers of our types and a raw writer of garbage payloads
# (dds_badinput_test.cpp, domains 220..224), and the checks of one sample as pure functions
# (tests/unit/<service>/validation_test.cpp).
shipauto_test(dds_badinput_test badinput SOURCES dds_badinput_test.cpp
              LIBS recorder_lib shipauto_dds shipauto_idl SQLite::SQLite3 TIMEOUT 180)
add_dependencies(dds_badinput_test shipauto-wave-estimator shipauto-stability-monitor shipauto-return-planner
                 shipauto-recorder)
shipauto_test(validation_test badinput SOURCES ../unit/wave_estimator/validation_test.cpp
              ../unit/stability_monitor/validation_test.cpp ../unit/return_planner/validation_test.cpp
              LIBS wave_estimator_validation stability_monitor_validation return_planner_validation)
# A Cyclone DDS publisher of bad samples to the stability monitor (cyclone_badinput.c), with
# the idlc-generated types of tests/interop when that directory is built (Cyclone DDS found).
if(TARGET shipauto_cyclone_types)
  add_executable(shipauto_cyclone_badinput cyclone_badinput.c)
  target_link_libraries(shipauto_cyclone_badinput PRIVATE shipauto_cyclone_types m)
  set_target_properties(shipauto_cyclone_badinput PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
  target_compile_options(shipauto_cyclone_badinput PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(dds_badinput_test PRIVATE
                             SHIPAUTO_CYCLONE_BADINPUT="$<TARGET_FILE:shipauto_cyclone_badinput>")
  add_dependencies(dds_badinput_test shipauto_cyclone_badinput)
endif()
