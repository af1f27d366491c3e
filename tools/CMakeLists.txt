add_subdirectory(cli)
add_executable(walkthrough
  walkthrough/main.cpp
  walkthrough/render_command.cpp
  walkthrough/aqm_command.cpp
  walkthrough/heat_map.cpp
  walkthrough/pixel_font.cpp
  walkthrough/contact_sheet.cpp
  walkthrough/sheet_command.cpp
  walkthrough/path_command.cpp
  walkthrough/scene_file_options.cpp
  walkthrough/progress.cpp
  walkthrough/info_command.cpp
  walkthrough/bench_command.cpp walkthrough/bench_child.cpp walkthrough/bench_stats.cpp walkthrough/bench_quality.cpp walkthrough/bench_report.cpp
  walkthrough/signals.cpp)
target_include_directories(walkthrough PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(walkthrough PRIVATE wt_run wt_cli nlohmann_json::nlohmann_json)
add_subdirectory(trace_bench)
add_subdirectory(aqm_bench)
add_subdirectory(warp_bench)
add_subdirectory(filter_bench)
add_subdirectory(plan_bench)
