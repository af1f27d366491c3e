wt_library(wt_warp
  warp_equation.cpp
  warp_order.cpp
  forward_warp.cpp
  blend.cpp
  keyframe_shading.cpp
  keyframe_reflections.cpp
  middle_frame_records.cpp
  pixel_flow.cpp)
target_link_libraries(wt_warp PUBLIC wt_texture)
