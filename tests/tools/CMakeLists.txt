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
wt_cli_test(aqm_cli_test)
wt_cli_test(chunk_cli_test)
wt_cli_test(bench_cli_test)
# The two 10,000-frame runs take 5-8 minutes each beside one another on two cores.
wt_cli_test(memory_cli_test TIMEOUT 1500)
wt_cli_test(hybrid_cli_test)
wt_cli_test(resume_cli_test)
wt_cli_test(unattended_cli_test)
