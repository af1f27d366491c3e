include(GoogleTest)
find_package(GTest REQUIRED)

# Tests run from the project root so that ../shared resolves as the design says. Each
# case has ctest's TIMEOUT of 600 s, or `TIMEOUT s` for a suite of long cases (the
# command line's --timeout does not override a test's own).
function(wt_test name)
  cmake_parse_arguments(WT "" "TIMEOUT" "" ${ARGN})
  if(NOT WT_TIMEOUT)
    set(WT_TIMEOUT 600)
  endif()
  add_executable(${name} ${WT_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${WT_TIMEOUT})
endfunction()

add_subdirectory(util)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(trace)
add_subdirectory(texture)
add_subdirectory(budgets)
add_subdirectory(tools)
add_subdirectory(aqm)
add_subdirectory(plan)
add_subdirectory(warp)
add_subdirectory(filter)
add_subdirectory(video)
add_subdirectory(reliability)
add_subdirectory(stream)
add_subdirectory(run)
