add_library(recorder_storage STATIC storage.cpp)
target_link_libraries(recorder_storage PUBLIC shipauto_sqlite Threads::Threads PRIVATE shipauto_warnings)
target_include_directories(recorder_storage PUBLIC ${CMAKE_SOURCE_DIR})

add_library(recorder_lib STATIC config.cpp discovery.cpp node.cpp raw_type.cpp)
target_link_libraries(recorder_lib PUBLIC recorder_storage shipauto_config shipauto_dds shipauto_runtime
                      shipauto_idl_texts PRIVATE shipauto_warnings)
shipauto_service(shipauto-recorder recorder_lib)
