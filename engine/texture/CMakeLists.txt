# Patterns, footprints, image texture maps and the re-texturing rule, shared by the
# tracer, the warp and the filter.
wt_library(wt_texture footprint.cpp pattern.cpp retexture.cpp texture_maps.cpp)
target_link_libraries(wt_texture PUBLIC wt_scene PRIVATE ${CMAKE_DL_LIBS})
# The texture system, OpenImageIO, in a module loaded only by scenes with texture maps
# (texture_backend.hpp says why). Through pkg-config: Debian's CMake package of
# OpenImageIO names OpenCV's headers, which it does not need.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_library(wt_texture_oiio MODULE oiio_backend.cpp)
target_include_directories(wt_texture_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wt_texture_oiio PRIVATE PkgConfig::OIIO)
target_compile_definitions(wt_texture PRIVATE
  WT_TEXTURE_MODULE="$<TARGET_FILE:wt_texture_oiio>")
add_dependencies(wt_texture wt_texture_oiio)
# The tiles' box means loop over a pixel's taps with floor(): GCC turns such loops into
# vector code only when it may assume that floating-point operations raise no traps
# (nothing here enables them); IEEE results are unchanged, bit for bit.
set_source_files_properties(pattern.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
