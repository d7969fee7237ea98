shipauto_core_library(wave_estimator_core core/wave_estimator.cpp core/tone_fit.cpp core/wave_vector.cpp core/phase_advance.cpp
                      core/dispersion.cpp)

# The checks of incoming samples: pure functions of the IDL structs (unit tests, fuzz targets).
add_library(wave_estimator_validation STATIC validation.cpp)
target_link_libraries(wave_estimator_validation PUBLIC shipauto_core shipauto_idl PRIVATE shipauto_warnings)

add_library(wave_estimator_lib STATIC config.cpp fit_worker.cpp node.cpp)
target_link_libraries(wave_estimator_lib PUBLIC wave_estimator_core wave_estimator_validation shipauto_config shipauto_dds shipauto_runtime
                      shipauto_idl PRIVATE shipauto_warnings)
shipauto_service(shipauto-wave-estimator wave_estimator_lib)
