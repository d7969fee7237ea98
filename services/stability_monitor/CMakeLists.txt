shipauto_core_library(stability_monitor_core core/restoring_moment.cpp core/assessment.cpp)

add_library(stability_monitor_lib STATIC config.cpp node.cpp)
target_link_libraries(stability_monitor_lib PUBLIC stability_monitor_core shipauto_config shipauto_dds
                      shipauto_runtime shipauto_idl PRIVATE shipauto_warnings)
shipauto_service(shipauto-stability-monitor stability_monitor_lib)
