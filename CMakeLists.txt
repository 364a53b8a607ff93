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
# -march=native for the library: ON in the README's `make` builds (Makefile), OFF for wheels and
# installs that run on other machines.
option(FMCWNET_NATIVE "Compile the library for this machine's CPU (-march=native)" OFF)

# compile_commands.json in the build folder, for clangd / clang-tidy (top-level builds).
if(FMCWNET_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(fmcwnetDependencies)
include(GNUInstallDirs)

# Warnings for our own targets only (never exported).
add_library(fmcwnet_warnings INTERFACE)
target_compile_options(fmcwnet_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${FMCWNET_WERROR}>:-Werror>)

# The public API: exactly these headers are installed (and nothing else under include/ may exist:
# the public_headers_listed test checks it). Internal headers live beside their sources in src/
# (#include "<concept>/name.hpp", on the library's PRIVATE include path).
# Per concept: its umbrella header include/fmcwnet/<concept>.hpp and these include/fmcwnet/<concept>/
# headers; plus include/fmcwnet/fmcwnet.hpp, the umbrella of all.
set(FMCWNET_API_calibration
    batch batch_spline calibrate checks epoch_solver faults faults_montecarlo geodesy layout
    montecarlo simulate types)
set(FMCWNET_API_core angles error limits random version)
set(FMCWNET_API_detection
    autocorrelation cfar clutter crb cube detector fft_chain music music_spectrum range_doppler refine
    simulation subspace tone_map waveform zoom)
set(FMCWNET_API_tracking assignment tracker)
set(FMCWNET_PUBLIC_HEADERS include/fmcwnet/fmcwnet.hpp)
foreach(concept calibration core detection tracking)
  list(APPEND FMCWNET_PUBLIC_HEADERS include/fmcwnet/${concept}.hpp)
  foreach(name ${FMCWNET_API_${concept}})
    list(APPEND FMCWNET_PUBLIC_HEADERS include/fmcwnet/${concept}/${name}.hpp)
  endforeach()
endforeach()

# The version header, generated from project(... VERSION ...) above (the one place it is written).
set(FMCWNET_GENERATED_INCLUDE_DIR "${PROJECT_BINARY_DIR}/generated/include")
configure_file(cmake/version.hpp.in "${FMCWNET_GENERATED_INCLUDE_DIR}/fmcwnet/version_number.hpp" @ONLY)

# The library: the public headers above, compiled parts and internal headers in src/.
file(GLOB_RECURSE FMCWNET_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/*.cpp")
add_library(fmcwnet STATIC ${FMCWNET_SOURCES})
add_library(fmcwnet::fmcwnet ALIAS fmcwnet)
target_compile_features(fmcwnet PUBLIC cxx_std_17)
target_include_directories(fmcwnet PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                          $<BUILD_INTERFACE:${FMCWNET_GENERATED_INCLUDE_DIR}>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                           PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fmcwnet PUBLIC Eigen3::Eigen Threads::Threads
                              PRIVATE PkgConfig::FFTW3 fmcwnet_deps::GeographicLib
                                      $<BUILD_INTERFACE:fmcwnet_warnings>)
if(FMCWNET_NATIVE)
  # PUBLIC, so exported too: the public headers hold Eigen types whose alignment
  # (EIGEN_MAX_ALIGN_BYTES) follows the SIMD flags, so every translation unit that includes them
  # must be compiled with the same -march (mixing them aborts on Eigen's alignment asserts).
  target_compile_options(fmcwnet PUBLIC -march=native)
  # GCC 12 reports Eigen's AVX/AVX-512 intrinsics as maybe-uninitialized (avxintrin.h: __m256d
  # __Y = __Y) and out of bounds (avx512fintrin.h loads of an Eigen::Vector3d): false positives.
  target_compile_options(fmcwnet_warnings INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
                                                   $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)
endif()
set_target_properties(fmcwnet PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME fmcwnet)

# The internal headers for the test and benchmark executables (never installed or exported).
add_library(fmcwnet_internal INTERFACE)
target_include_directories(fmcwnet_internal INTERFACE ${PROJECT_SOURCE_DIR}/src)

if(NOT SKBUILD)
  include(CMakePackageConfigHelpers)
  set(FMCWNET_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/fmcwnet")
  install(TARGETS fmcwnet EXPORT fmcwnetTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  foreach(header ${FMCWNET_PUBLIC_HEADERS})
    get_filename_component(header_dir "${header}" DIRECTORY)
    string(REGEX REPLACE "^include/?" "" header_dir "${header_dir}")
    install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${header_dir})
  endforeach()
  install(FILES "${FMCWNET_GENERATED_INCLUDE_DIR}/fmcwnet/version_number.hpp"
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fmcwnet)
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
