find_package(GTest 1.10 CONFIG REQUIRED)
include(GoogleTest)

# One test executable per concept folder under tests/cpp (core, calibration, detection, ...).
file(GLOB FMCWNET_TEST_DIRS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/cpp/*")
foreach(dir ${FMCWNET_TEST_DIRS})
  if(IS_DIRECTORY "${dir}")
    get_filename_component(name "${dir}" NAME)
    file(GLOB sources CONFIGURE_DEPENDS "${dir}/*.cpp")
    if(sources)
      add_executable(test_${name} ${sources})
      target_link_libraries(test_${name} PRIVATE fmcwnet::fmcwnet fmcwnet_internal GTest::gtest_main
                                                 fmcwnet_warnings)
      target_compile_definitions(test_${name} PRIVATE FMCWNET_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
      gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60)
    endif()
  endif()
endforeach()

# The installed package config works for a consumer: install to a scratch prefix, build tests/consumer.
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-check
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_install.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)

# include/ holds the listed public headers and nothing else (CMakeLists.txt, FMCWNET_PUBLIC_HEADERS).
string(REPLACE ";" "," _listed "${FMCWNET_PUBLIC_HEADERS}")
add_test(NAME public_headers_listed
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} "-DLISTED=${_listed}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_public_headers.cmake)
