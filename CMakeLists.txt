cmake_minimum_required(VERSION 3.22)
project(shipauto VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

include(GNUInstallDirs)

# Every program in one directory: `shipauto launch` finds the services next to itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SHIPAUTO_BUILD_TESTS "Build the test suite" ON)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# Warnings as errors on our code only (generated code has its own target).
add_library(shipauto_warnings INTERFACE)
target_compile_options(shipauto_warnings INTERFACE -Wall -Wextra -Werror)
target_compile_definitions(shipauto_warnings INTERFACE SHIPAUTO_VERSION="${PROJECT_VERSION}")
target_include_directories(shipauto_warnings INTERFACE ${CMAKE_SOURCE_DIR})

# A pure model library: links Eigen and common/core only (no DDS, no YAML).
function(shipauto_core_library name)
  add_library(${name} STATIC ${ARGN})
  target_link_libraries(${name} PUBLIC shipauto_core Eigen3::Eigen PRIVATE shipauto_warnings)
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
endfunction()

# A service executable: main.cpp plus its library of config and node.
function(shipauto_service name)
  add_executable(${name} main.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} shipauto_service_main shipauto_warnings)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)

if(SHIPAUTO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()


# Installation layout and unit files (deploy/CMakeLists.txt).
if(EXISTS ${CMAKE_SOURCE_DIR}/deploy/CMakeLists.txt)
  add_subdirectory(deploy)
endif()
