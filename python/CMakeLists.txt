# The _core extension (scikit-build-core builds this; a plain CMake build can too).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT pybind11_DIR)
  # Prefer the pybind11 of the Python we build for (PyPI), else the system's (Debian).
  execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_pybind11_dir)
    set(pybind11_DIR "${_pybind11_dir}")
  endif()
endif()
find_package(pybind11 2.10 CONFIG REQUIRED)

file(GLOB FMCWNET_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp")
python_add_library(_core MODULE ${FMCWNET_BINDING_SOURCES} WITH_SOABI)
target_link_libraries(_core PRIVATE fmcwnet::fmcwnet pybind11::headers fmcwnet_warnings)
set_target_properties(_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The bundled RADAR.json presets travel with the package (detection.radar.preset_path).
if(SKBUILD)
  install(TARGETS _core LIBRARY DESTINATION fmcwnet)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/data/radars/" DESTINATION fmcwnet/radars
          FILES_MATCHING PATTERN "*.json")
else()
  # In-tree use (no pip): the build folder's python/ holds a copy of the package sources with
  # _core beside them, so `PYTHONPATH=<build>/python` imports this build.
  set(_pkg "${PROJECT_BINARY_DIR}/python/fmcwnet")
  set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${_pkg}")
  add_custom_target(fmcwnet_python_sources ALL
                    COMMAND ${CMAKE_COMMAND} -E copy_directory "${CMAKE_CURRENT_SOURCE_DIR}/fmcwnet" "${_pkg}"
                    COMMAND ${CMAKE_COMMAND} -E copy_directory "${PROJECT_SOURCE_DIR}/data/radars" "${_pkg}/radars"
                    COMMENT "Copying the fmcwnet Python sources into ${_pkg}")
  add_dependencies(_core fmcwnet_python_sources)
endif()
