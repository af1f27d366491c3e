add_executable(aqm_bench aqm_bench.cpp)
target_link_libraries(aqm_bench PRIVATE wt_aqm wt_cli)
