cmake_minimum_required(VERSION 3.18)
project(fmcwnet VERSION 0.1.0 DESCRIPTION "FMCW anti-drone radar network signal processing" LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(FMCWNET_TOP_LEVEL ON)
else()
  set(FMCWNET_TOP_LEVEL OFF)
endif()

option(FMCWNET_BUILD_TESTS "Build the GoogleTest suites" ${FMCWNET_TOP_LEVEL})
option(FMCWNET_BUILD_BENCHMARKS "Build the Google Benchmark suites" ${FMCWNET_TOP_LEVEL})
option(FMCWNET_BUILD_PYTHON "Build the _core Python extension" ${FMCWNET_TOP_LEVEL})
option(FMCWNET_WERROR "Treat compiler warnings as errors (CI switch)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(fmcwnetDependencies)
include(GNUInstallDirs)

# Warnings for our own targets only (never exported).
add_library(fmcwnet_warnings INTERFACE)
target_compile_options(fmcwnet_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${FMCWNET_WERROR}>:-Werror>)

# The library: header-heavy (include/fmcwnet), compiled parts in src/.
file(GLOB_RECURSE FMCWNET_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/*.cpp")
add_library(fmcwnet STATIC ${FMCWNET_SOURCES})
add_library(fmcwnet::fmcwnet ALIAS fmcwnet)
target_compile_features(fmcwnet PUBLIC cxx_std_17)
target_include_directories(fmcwnet PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fmcwnet PUBLIC Eigen3::Eigen Threads::Threads
                              PRIVATE PkgConfig::FFTW3 fmcwnet_deps::GeographicLib
                                      $<BUILD_INTERFACE:fmcwnet_warnings>)
set_target_properties(fmcwnet PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME fmcwnet)

if(NOT SKBUILD)
  include(CMakePackageConfigHelpers)
  set(FMCWNET_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/fmcwnet")
  install(TARGETS fmcwnet EXPORT fmcwnetTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT fmcwnetTargets NAMESPACE fmcwnet:: DESTINATION ${FMCWNET_CMAKE_DIR})
  configure_package_config_file(cmake/fmcwnetConfig.cmake.in
                                "${PROJECT_BINARY_DIR}/fmcwnetConfig.cmake"
                                INSTALL_DESTINATION ${FMCWNET_CMAKE_DIR})
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/fmcwnetConfigVersion.cmake"
                                   COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/fmcwnetConfig.cmake"
                "${PROJECT_BINARY_DIR}/fmcwnetConfigVersion.cmake"
                cmake/fmcwnetDependencies.cmake
          DESTINATION ${FMCWNET_CMAKE_DIR})
endif()

if(FMCWNET_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(FMCWNET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FMCWNET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
