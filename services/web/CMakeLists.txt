# The display's pure part (core/): the latest-sample store, the state document, the client
# limits. No DDS, no YAML, no HTTP library.
shipauto_core_library(web_core core/store.cpp core/state_json.cpp core/limits.cpp)

# The page (assets/), embedded into the binary at build time.
set(WEB_ASSETS index.html app.js style.css)
set(WEB_ASSET_PATHS)
foreach(name IN LISTS WEB_ASSETS)
  list(APPEND WEB_ASSET_PATHS ${CMAKE_CURRENT_SOURCE_DIR}/assets/${name})
endforeach()
set(WEB_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(
  OUTPUT ${WEB_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DASSET_DIR=${CMAKE_CURRENT_SOURCE_DIR}/assets "-DFILES=${WEB_ASSETS}"
          -DOUT=${WEB_ASSETS_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake ${WEB_ASSET_PATHS}
  COMMENT "Embedding the web page"
  VERBATIM)

pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The configuration alone (also for `shipauto validate-config`).
add_library(web_config STATIC config.cpp)
target_link_libraries(web_config PUBLIC web_core shipauto_config PRIVATE shipauto_warnings)

add_library(web_lib STATIC node.cpp http_server.cpp ${WEB_ASSETS_CPP})
target_link_libraries(web_lib PUBLIC web_config web_core shipauto_sample_fields stability_monitor_core stability_monitor_level wave_estimator_core shipauto_config
                      shipauto_dds shipauto_runtime shipauto_idl PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
                      PRIVATE shipauto_warnings)
shipauto_service(shipauto-web web_lib)
