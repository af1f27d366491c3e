# Bad inputs and numerical stress through the walkthrough program, and the fuzzers'
# corpora and regressions through the readers (see README "Reliability").
foreach(suite bad_input_test)
  wt_test(${suite} ${suite}.cpp)
  target_link_libraries(${suite} PRIVATE wt_io)
  target_compile_definitions(${suite} PRIVATE WT_BINARY="$<TARGET_FILE:walkthrough>")
  add_dependencies(${suite} walkthrough)
endforeach()
wt_test(fuzz_regression_test fuzz_regression_test.cpp ${PROJECT_SOURCE_DIR}/tools/fuzz/fuzz_targets.cpp)
target_link_libraries(fuzz_regression_test PRIVATE wt_io)
