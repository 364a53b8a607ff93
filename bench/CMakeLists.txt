find_package(benchmark 1.6 CONFIG REQUIRED)
# One benchmark executable per source file: bench_<name>.
file(GLOB FMCWNET_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src ${FMCWNET_BENCH_SOURCES})
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fmcwnet::fmcwnet fmcwnet_internal benchmark::benchmark fmcwnet_warnings)
  target_compile_definitions(${name} PRIVATE FMCWNET_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
