# The engine's entry point: a whole render (scene, memory plan, stream, outputs) as one call.
wt_library(wt_run render_run.cpp run_memory.cpp frame_stats_json.cpp hybrid_evaluation.cpp
  frame_selection.cpp
  run_fingerprint.cpp)
# The commit the build is made from goes into every frame's fingerprint: a header that
# git_commit.cmake rewrites at every build where the commit changed.
add_custom_target(wt_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.hpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.hpp
  VERBATIM)
add_dependencies(wt_run wt_git_commit)
target_include_directories(wt_run PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_source_files_properties(run_fingerprint.cpp PROPERTIES COMPILE_DEFINITIONS
  "WT_VERSION=\"${PROJECT_VERSION}\"")
target_link_libraries(wt_run PUBLIC wt_stream wt_io nlohmann_json::nlohmann_json)
