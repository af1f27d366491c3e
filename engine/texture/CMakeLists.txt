# Patterns, footprints and the re-texturing rule, shared by the tracer, the warp and the filter.
wt_library(wt_texture footprint.cpp pattern.cpp retexture.cpp)
target_link_libraries(wt_texture PUBLIC wt_scene)
