wt_test(parallel_test parallel_test.cpp)
target_link_libraries(parallel_test PRIVATE wt_util)
