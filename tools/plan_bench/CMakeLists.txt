add_executable(segment_figure segment_figure.cpp)
target_include_directories(segment_figure PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(segment_figure PRIVATE wt_stream wt_io wt_cli)

add_executable(hybrid_quality hybrid_quality.cpp)
target_include_directories(hybrid_quality PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hybrid_quality PRIVATE wt_run wt_cli)

add_executable(error_breakdown error_breakdown.cpp)
target_include_directories(error_breakdown PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(error_breakdown PRIVATE wt_aqm wt_texture wt_io wt_cli)
