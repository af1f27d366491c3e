wt_test(render_cli_test render_cli_test.cpp)
target_link_libraries(render_cli_test PRIVATE wt_io)
target_compile_definitions(render_cli_test PRIVATE WT_BINARY="$<TARGET_FILE:walkthrough>")
add_dependencies(render_cli_test walkthrough)
