#pragma once
// A walkthrough's camera path: keyframed eye / target / up / fov, interpolated with
// centripetal Catmull-Rom on positions (eye and target), up likewise then normalised,
// fov linearly. Keys are placed at frames; the path covers frames 0 .. last key frame.
#include "engine/scene/camera.hpp"

#include <Imath/ImathBox.h>

#include <string>
#include <vector>

namespace wt {

struct PathKey {
  double frame = 0;
  Imath::V3d eye{0, 0, 0};
  Imath::V3d target{0, 0, 1};
  Imath::V3d up{0, 1, 0};
  double fov = 60;  // vertical, degrees
};

struct CameraPose {
  Imath::V3d eye, target, up;
  double fov = 60;
  Camera camera(int width, int height) const {
    return Camera::look_at(eye, target, up, fov, width, height);
  }
};

class CameraPath {
 public:
  CameraPath() = default;
  // Keys must be at least two, strictly increasing in frame, finite, with 0 < fov < 180
  // and eye != target; the first key may sit at any frame >= 0 (the path holds before
  // it). Throws wt::Error naming `origin` (a file name or "built-in path") and the key.
  CameraPath(std::vector<PathKey> keys, double fps, std::string origin);

  // Pose at a (fractional) path frame, clamped to the keys' range.
  CameraPose pose(double frame) const;
  // Number of frames of the path as authored: last key frame + 1.
  int frame_count() const;
  double fps() const { return fps_; }
  const std::vector<PathKey>& keys() const { return keys_; }

 private:
  std::vector<PathKey> keys_;
  double fps_ = 30;
};

// The frames of a run: a path played with --length (resampling) and --repeat (forth and
// back K times at the path's own speed). Frame i of the walkthrough maps to a path frame.
class Walkthrough {
 public:
  // length <= 0 keeps the path's own frame count; repeat >= 1.
  Walkthrough(CameraPath path, int length, int repeat);
  int frame_count() const { return frames_; }
  double path_frame(int frame) const;
  CameraPose pose(int frame) const { return path_.pose(path_frame(frame)); }
  Camera camera(int frame, int width, int height) const {
    return pose(frame).camera(width, height);
  }
  const CameraPath& path() const { return path_; }

 private:
  CameraPath path_;
  int single_ = 0;  // frames of one pass
  int frames_ = 0;
  int repeat_ = 1;
};

// A sensible path for a scene that comes without one: a slow walk at eye height inside
// the bounds, looking along -z of the scene (the OBJ convention) with a gentle turn.
CameraPath default_path(const Imath::Box3f& bounds, const Imath::V3d& up);

}  // namespace wt
