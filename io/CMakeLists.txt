wt_library(wt_io
  obj_reader.cpp
  path_reader.cpp
  path_writer.cpp
  exr_io.cpp
  png_io.cpp
  output_pattern.cpp
  atomic_file.cpp
  scene_source.cpp
  video_stream.cpp
  encoder_process.cpp
  file_fingerprint.cpp
  light_cache_folder.cpp)
target_link_libraries(wt_io PUBLIC wt_scene wt_trace OpenEXR::OpenEXR PNG::PNG
  PRIVATE tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json)
