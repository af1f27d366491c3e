include(GoogleTest)
find_package(GTest REQUIRED)

# Tests run from the project root so that ../shared resolves as the design says.
function(wt_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(trace)
add_subdirectory(tools)
add_subdirectory(aqm)
add_subdirectory(plan)
add_subdirectory(warp)
add_subdirectory(filter)
add_subdirectory(video)
