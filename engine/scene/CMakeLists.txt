wt_library(wt_scene
  scene.cpp
  scene_light.cpp
  free_space.cpp
  camera.cpp
  camera_path.cpp
  atrium.cpp
  cornell.cpp
  builder.cpp)
target_link_libraries(wt_scene PUBLIC wt_util)
