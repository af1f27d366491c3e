wt_library(wt_trace
  embree_scene.cpp
  surface.cpp
  direct_light.cpp
  indirect_light.cpp
  integrator.cpp
  tracer.cpp
  light_cache.cpp)
target_link_libraries(wt_trace PUBLIC wt_texture wt_budgets embree)
