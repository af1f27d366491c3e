add_executable(filter_bench filter_bench.cpp)
target_include_directories(filter_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(filter_bench PRIVATE wt_filter wt_aqm wt_trace wt_cli)

add_executable(coverage_bench coverage_bench.cpp)
target_include_directories(coverage_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(coverage_bench PRIVATE wt_run wt_io wt_cli)
