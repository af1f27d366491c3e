# Patterns, footprints, image texture maps and the re-texturing rule, shared by the
# tracer, the warp and the filter. OpenImageIO through pkg-config: Debian's CMake package
# of it names OpenCV's headers, which the library does not need.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
wt_library(wt_texture footprint.cpp pattern.cpp retexture.cpp texture_maps.cpp)
target_link_libraries(wt_texture PUBLIC wt_scene PRIVATE PkgConfig::OIIO)
