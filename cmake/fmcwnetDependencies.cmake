# Finds fmcwnet's dependencies. Used by the build and by the installed package config, so that a
# consumer of the static library gets the same imported targets (how each is found: below).
include(CMakeFindDependencyMacro)

find_dependency(Eigen3 3.4 CONFIG)
find_dependency(Threads)

# FFTW ships pkg-config files only.
find_dependency(PkgConfig)
if(NOT TARGET PkgConfig::FFTW3)
  pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
endif()

# GeographicLib ships a find module (not a package config) in its cmake folder.
if(NOT TARGET fmcwnet_deps::GeographicLib)
  list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib /usr/local/share/cmake/geographiclib
       /usr/lib/cmake/GeographicLib)
  find_dependency(GeographicLib)
  add_library(fmcwnet_deps::GeographicLib INTERFACE IMPORTED)
  set_target_properties(fmcwnet_deps::GeographicLib PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${GeographicLib_LIBRARIES}")
endif()
