# The engine's entry point: a whole render (scene, memory plan, stream, outputs) as one call.
wt_library(wt_run render_run.cpp run_memory.cpp frame_stats_json.cpp hybrid_evaluation.cpp)
target_link_libraries(wt_run PUBLIC wt_stream wt_io nlohmann_json::nlohmann_json)
