#pragma once
// The scenes made in code, with their own camera paths.
#include "engine/scene/camera_path.hpp"
#include "engine/scene/scene.hpp"

namespace wt {

// A three-storey atrium in the spirit of the paper's case study: two rows of columns
// with arches and galleries that occlude one another as the camera walks the nave, a
// finely tiled floor that aliases at one sample per pixel, a mirror, a glass sphere, a
// glossy torus, and skylight and aisle area lights.
Scene make_atrium();
// 200 frames at 30 fps down the nave, with forward motion and turns.
CameraPath atrium_path();

// The Cornell box from Cornell's published measurements (converted to metres).
Scene make_cornell_box();
CameraPath cornell_path();

}  // namespace wt
