# The walkthrough program run as users run it: each suite gets its path as WT_BINARY and
# is built after it.
function(wt_cli_test name)
  wt_test(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE wt_io nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE WT_BINARY="$<TARGET_FILE:walkthrough>")
  add_dependencies(${name} walkthrough)
endfunction()

wt_cli_test(render_cli_test)
target_link_libraries(render_cli_test PRIVATE wt_run)  # the engine's defaults
wt_cli_test(aqm_cli_test)
wt_cli_test(chunk_cli_test)
wt_cli_test(bench_cli_test)
# The two 10,000-frame runs take 2-5 minutes each beside one another on two cores.
wt_cli_test(memory_cli_test TIMEOUT 1500)
wt_cli_test(hybrid_cli_test)
wt_cli_test(resume_cli_test)
wt_cli_test(unattended_cli_test)
wt_cli_test(frames_cli_test)
wt_cli_test(sheet_cli_test)
wt_cli_test(tools_cli_test)
target_compile_definitions(tools_cli_test PRIVATE
  WT_TRACE_BENCH="$<TARGET_FILE:trace_bench>" WT_FILTER_BENCH="$<TARGET_FILE:filter_bench>"
  WT_WARP_BENCH="$<TARGET_FILE:warp_bench>" WT_FIXED_QUALITY="$<TARGET_FILE:fixed_quality>"
  WT_COVERAGE_BENCH="$<TARGET_FILE:coverage_bench>"
  WT_AQM_BENCH="$<TARGET_FILE:aqm_bench>" WT_HYBRID_QUALITY="$<TARGET_FILE:hybrid_quality>"
  WT_SEGMENT_FIGURE="$<TARGET_FILE:segment_figure>"
  WT_ERROR_BREAKDOWN="$<TARGET_FILE:error_breakdown>")
add_dependencies(tools_cli_test trace_bench filter_bench coverage_bench warp_bench fixed_quality aqm_bench
  hybrid_quality segment_figure error_breakdown)

# The contact sheet's layout and thumbnails, from the program's own sources.
wt_test(contact_sheet_test contact_sheet_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/walkthrough/contact_sheet.cpp
  ${PROJECT_SOURCE_DIR}/tools/walkthrough/pixel_font.cpp)
target_include_directories(contact_sheet_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(contact_sheet_test PRIVATE wt_util)
