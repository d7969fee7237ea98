# Fault tests (issue 8, ctest label `fault`): SIGKILL of each service in a running pipeline
# and its restart, SIGSTOP past the systemd watchdog, restart storms. Real processes on their
# own domains (211-219); every case runs alone (RUN_SERIAL) because it measures times.
find_program(SHIPAUTO_FAULT_FASTDDS fastdds PATHS /usr/bin NO_CACHE)
if(NOT SHIPAUTO_FAULT_FASTDDS)
  set(SHIPAUTO_FAULT_FASTDDS /usr/bin/fastdds)
endif()

add_executable(fault_test fault_test.cpp)
target_link_libraries(fault_test PRIVATE simulator_lib wave_estimator_lib stability_monitor_lib return_planner_lib
                      recorder_lib shipauto_dds shipauto_idl SQLite::SQLite3 shipauto_test_process GTest::gtest
                      GTest::gtest_main shipauto_warnings)
target_compile_definitions(fault_test PRIVATE SHIPAUTO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           SHIPAUTO_BINARY_DIR="${CMAKE_BINARY_DIR}" SHIPAUTO_FASTDDS_TOOL="${SHIPAUTO_FAULT_FASTDDS}")
add_dependencies(fault_test shipauto-simulator shipauto-wave-estimator shipauto-stability-monitor
                 shipauto-return-planner shipauto-recorder)

# One TIMEOUT per part (about 3x what each takes on a loaded 2-core machine).
gtest_discover_tests(fault_test TEST_FILTER "Faults.KillEachServiceInTurn" TEST_LIST fault_kill_tests
                     PROPERTIES LABELS fault TIMEOUT 240 RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
gtest_discover_tests(fault_test TEST_FILTER "Faults.StoppedServiceStopsItsWatchdog" TEST_LIST fault_watchdog_tests
                     PROPERTIES LABELS fault TIMEOUT 120 RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
gtest_discover_tests(fault_test TEST_FILTER "EveryService/RestartStorm.*" TEST_LIST fault_storm_tests
                     PROPERTIES LABELS fault TIMEOUT 120 RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
gtest_discover_tests(fault_test TEST_FILTER "Faults.ABrokenShmPortFileDoesNotHangStartUp" TEST_LIST fault_port_tests
                     PROPERTIES LABELS fault TIMEOUT 120 RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
gtest_discover_tests(fault_test TEST_FILTER "Faults.AFrozenThenKilledReaderGetsItsInputsAgainAfterItsRestart"
                     TEST_LIST fault_frozen_tests PROPERTIES LABELS fault TIMEOUT 180 RUN_SERIAL TRUE
                     DISCOVERY_TIMEOUT 30)
