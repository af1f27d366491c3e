wt_library(wt_plan chunk_range.cpp key_spacing.cpp segment_analysis.cpp segment_recursion.cpp)
target_link_libraries(wt_plan PUBLIC wt_scene wt_warp wt_aqm wt_filter)
