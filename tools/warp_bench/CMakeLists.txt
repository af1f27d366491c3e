add_executable(warp_bench warp_bench.cpp)
target_include_directories(warp_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(warp_bench PRIVATE wt_stream wt_io wt_cli)

add_executable(fixed_quality fixed_quality.cpp)
target_include_directories(fixed_quality PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fixed_quality PRIVATE wt_stream wt_io wt_cli)
