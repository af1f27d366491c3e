# The engine's entry point: a whole render (scene, memory plan, stream, outputs) as one call.
wt_library(wt_run render_run.cpp run_memory.cpp frame_stats_json.cpp hybrid_evaluation.cpp
  frame_selection.cpp
  run_fingerprint.cpp)
# The commit the build was configured at goes into every frame's fingerprint.
execute_process(COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE WT_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT WT_GIT_COMMIT)
  set(WT_GIT_COMMIT unknown)
endif()
set_source_files_properties(run_fingerprint.cpp PROPERTIES COMPILE_DEFINITIONS
  "WT_VERSION=\"${PROJECT_VERSION}\";WT_GIT_COMMIT=\"${WT_GIT_COMMIT}\"")
target_link_libraries(wt_run PUBLIC wt_stream wt_io nlohmann_json::nlohmann_json)
