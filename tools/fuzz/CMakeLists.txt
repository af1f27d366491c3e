# libFuzzer targets (WT_FUZZ=ON, clang): one per reader, see tools/fuzz/run-fuzzers.sh.
set(WT_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# The readers and what they include are instrumented for coverage as well as checked.
foreach(lib wt_io wt_scene)
  target_compile_options(${lib} PRIVATE -g -fsanitize=fuzzer-no-link ${WT_FUZZ_SANITIZERS})
endforeach()
foreach(t obj path exr png)
  add_executable(fuzz_${t} fuzz_${t}.cpp fuzz_targets.cpp)
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${t} PRIVATE wt_io)
  target_compile_options(fuzz_${t} PRIVATE -g -fsanitize=fuzzer-no-link ${WT_FUZZ_SANITIZERS})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${WT_FUZZ_SANITIZERS})
endforeach()
# tinyobjloader's parser compiled here, instrumented: its definitions take precedence over
# the shared library's, so the fuzzer sees coverage inside the parser too.
target_sources(fuzz_obj PRIVATE tinyobj_instrumented.cpp)
target_link_libraries(fuzz_obj PRIVATE tinyobjloader::tinyobjloader)
