shipauto_core_library(sensor_bridge_core core/plane.cpp core/own_ship.cpp core/targets.cpp core/route.cpp)
target_link_libraries(sensor_bridge_core PUBLIC shipauto_nmea)

# The configuration alone (no libgps): `shipauto validate-config` links only this.
add_library(sensor_bridge_config STATIC config.cpp)
target_link_libraries(sensor_bridge_config PUBLIC sensor_bridge_core shipauto_config shipauto_net PRIVATE shipauto_warnings)

pkg_check_modules(LIBGPS REQUIRED IMPORTED_TARGET libgps)

add_library(sensor_bridge_lib STATIC inputs.cpp node.cpp)
target_link_libraries(sensor_bridge_lib PUBLIC sensor_bridge_config shipauto_dds shipauto_runtime shipauto_idl
                      PkgConfig::LIBGPS PRIVATE shipauto_warnings)
shipauto_service(shipauto-sensor-bridge sensor_bridge_lib)
