# The alert core (core/alerts.hpp): pure, no DDS, no sockets.
shipauto_core_library(alerts_core core/alerts.cpp)
target_link_libraries(alerts_core PUBLIC shipauto_nmea)

add_library(alerts_lib STATIC config.cpp node.cpp udp.cpp)
target_link_libraries(alerts_lib PUBLIC alerts_core shipauto_nmea shipauto_config shipauto_dds shipauto_runtime shipauto_idl
                      PRIVATE shipauto_warnings)
shipauto_service(shipauto-alerts alerts_lib)
