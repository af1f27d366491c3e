wt_library(wt_stream derive_frame.cpp visibility_probe.cpp frame_source.cpp keyframe_stage.cpp frame_stream.cpp)
target_link_libraries(wt_stream PUBLIC wt_plan wt_filter wt_trace wt_warp wt_budgets Threads::Threads)
