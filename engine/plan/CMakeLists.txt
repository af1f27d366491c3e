wt_library(wt_plan key_spacing.cpp)
target_link_libraries(wt_plan PUBLIC wt_scene)
