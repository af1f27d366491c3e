add_executable(warp_bench warp_bench.cpp)
target_include_directories(warp_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(warp_bench PRIVATE wt_warp)
