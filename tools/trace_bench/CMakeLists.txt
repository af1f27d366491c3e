add_executable(trace_bench trace_bench.cpp)
target_include_directories(trace_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(trace_bench PRIVATE wt_trace wt_io wt_cli)
