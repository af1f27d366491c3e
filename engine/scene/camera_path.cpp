#include "engine/scene/camera_path.hpp"

#include "engine/util/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>

namespace wt {

using Imath::V3d;

namespace {

bool finite(const V3d& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Shortest faithful form, so "frame 30" reads as authored.
std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(12) << v;
  return s.str();
}

// Same tests as Camera::look_at, so that a path that validates never yields a camera
// that throws at a key.
void validate_key(const PathKey& k, const std::string& where) {
  if (!std::isfinite(k.frame)) throw Error(where + ": frame is not finite");
  if (k.frame < 0)
    throw Error(where + ": frame " + num(k.frame) +
                " is negative (paths start at frame 0)");
  if (!finite(k.eye)) throw Error(where + ": eye is not finite");
  if (!finite(k.target)) throw Error(where + ": target is not finite");
  if (!finite(k.up)) throw Error(where + ": up is not finite");
  if (!std::isfinite(k.fov)) throw Error(where + ": fov is not finite");
  if (!(k.fov > 0.0 && k.fov < 180.0))
    throw Error(where + ": fov " + num(k.fov) + " is outside (0, 180) degrees");
  const V3d f = k.target - k.eye;
  const double flen = f.length();
  if (!(flen > 1e-12 * std::max(1.0, k.eye.length())))
    throw Error(where + ": eye and target coincide");
  const double ulen = k.up.length();
  if (ulen == 0.0 || !((f / flen).cross(k.up).length() > 1e-9 * ulen))
    throw Error(where + ": up is zero or parallel to the view direction");
}

// Knot spacing |b - a|^alpha with alpha = 1/2 (centripetal). The floor keeps coincident
// control points (a camera at rest) from making a zero interval and a 0/0 below.
double knot_interval(const V3d& a, const V3d& b, double floor) {
  return std::sqrt(std::max((b - a).length(), floor));
}

V3d blend(const V3d& a, const V3d& b, double ta, double tb, double t) {
  return a * ((tb - t) / (tb - ta)) + b * ((t - ta) / (tb - ta));
}

// Barry-Goldman pyramid for the span p1..p2 at local fraction s in [0, 1].
V3d catmull_rom(const V3d& p0, const V3d& p1, const V3d& p2, const V3d& p3, double s) {
  if (p1 == p2 || s <= 0.0) return p1;
  if (s >= 1.0) return p2;
  const double scale =
      std::max({(p1 - p0).length(), (p2 - p1).length(), (p3 - p2).length()});
  const double floor = 1e-9 * scale;
  const double t0 = 0.0;
  const double t1 = t0 + knot_interval(p0, p1, floor);
  const double t2 = t1 + knot_interval(p1, p2, floor);
  const double t3 = t2 + knot_interval(p2, p3, floor);
  const double t = t1 + s * (t2 - t1);
  const V3d a1 = blend(p0, p1, t0, t1, t);
  const V3d a2 = blend(p1, p2, t1, t2, t);
  const V3d a3 = blend(p2, p3, t2, t3, t);
  const V3d b1 = blend(a1, a2, t0, t2, t);
  const V3d b2 = blend(a2, a3, t1, t3, t);
  return blend(b1, b2, t1, t2, t);
}

// Control point k of a key attribute, with phantom ends reflected through the end keys
// (P_-1 = 2 P_0 - P_1) so the end spans get a natural tangent.
template <class Get>
V3d control(const std::vector<PathKey>& keys, std::ptrdiff_t k, Get get) {
  const auto n = static_cast<std::ptrdiff_t>(keys.size());
  if (k < 0) return get(keys[0]) * 2.0 - get(keys[1]);
  if (k >= n) return get(keys[n - 1]) * 2.0 - get(keys[n - 2]);
  return get(keys[k]);
}

template <class Get>
V3d spline(const std::vector<PathKey>& keys, std::ptrdiff_t i, double s, Get get) {
  return catmull_rom(control(keys, i - 1, get), control(keys, i, get),
                     control(keys, i + 1, get), control(keys, i + 2, get), s);
}

CameraPose pose_of(const PathKey& k) {
  return {k.eye, k.target, k.up.normalized(), k.fov};
}

// The same keys on frames 0 .. length - 1 (a linear retiming keeps every span's local
// fraction, so the motion is the path's, only slower or faster).
CameraPath retimed(const CameraPath& path, int length) {
  std::vector<PathKey> keys = path.keys();
  const double first = keys.front().frame, last = keys.back().frame;
  const double ratio = length > 1 ? (length - 1) / (last - first) : 1.0;
  for (PathKey& k : keys) k.frame = (k.frame - first) * ratio;
  keys.front().frame = 0.0;
  if (length > 1) keys.back().frame = length - 1;
  return CameraPath(std::move(keys), path.fps(), "resampled path");
}

}  // namespace

CameraPath::CameraPath(std::vector<PathKey> keys, double fps, std::string origin)
    : keys_(std::move(keys)), fps_(fps) {
  if (!std::isfinite(fps) || fps <= 0)
    throw Error(origin + ": fps must be a finite number > 0, got " + num(fps));
  if (keys_.size() < 2)
    throw Error(origin + ": a camera path needs at least 2 keys, got " +
                std::to_string(keys_.size()));
  for (std::size_t i = 0; i < keys_.size(); ++i)
    validate_key(keys_[i], origin + ": key " + std::to_string(i));
  if (keys_.front().frame == keys_.back().frame)
    throw Error(origin + ": zero-length path: first and last key are both at frame " +
                num(keys_.front().frame));
  for (std::size_t i = 1; i < keys_.size(); ++i) {
    const std::string where = origin + ": key " + std::to_string(i);
    if (keys_[i].frame == keys_[i - 1].frame)
      throw Error(where + ": duplicate key frame " + num(keys_[i].frame));
    if (keys_[i].frame < keys_[i - 1].frame)
      throw Error(where + ": frame " + num(keys_[i].frame) + " comes before key " +
                  std::to_string(i - 1) + "'s frame " + num(keys_[i - 1].frame) +
                  " (keys must be in increasing frame order)");
  }
}

CameraPose CameraPath::pose(double frame) const {
  if (keys_.size() < 2) throw Error("camera path: pose of an empty path");
  if (!std::isfinite(frame)) throw Error("camera path: frame is not finite");
  if (frame <= keys_.front().frame) return pose_of(keys_.front());
  if (frame >= keys_.back().frame) return pose_of(keys_.back());
  const auto next =
      std::upper_bound(keys_.begin(), keys_.end(), frame,
                       [](double f, const PathKey& k) { return f < k.frame; });
  const std::ptrdiff_t i = (next - keys_.begin()) - 1;
  const PathKey& a = keys_[i];
  const PathKey& b = keys_[i + 1];
  if (frame == a.frame) return pose_of(a);
  const double s = (frame - a.frame) / (b.frame - a.frame);

  CameraPose p;
  p.eye = spline(keys_, i, s, [](const PathKey& k) { return k.eye; });
  p.target = spline(keys_, i, s, [](const PathKey& k) { return k.target; });
  V3d up = spline(keys_, i, s, [](const PathKey& k) { return k.up.normalized(); });
  // The spline of unit vectors can pass near zero only for wildly turning keys; the
  // chord is the fallback, then the nearer key's up.
  if (!(up.length() > 1e-9)) up = a.up.normalized() * (1.0 - s) + b.up.normalized() * s;
  if (!(up.length() > 1e-9)) up = (s < 0.5 ? a : b).up;
  p.up = up.normalized();
  p.fov = a.fov + s * (b.fov - a.fov);
  return p;
}

int CameraPath::frame_count() const {
  if (keys_.empty()) return 0;
  return static_cast<int>(std::lround(keys_.back().frame)) + 1;
}

Walkthrough::Walkthrough(CameraPath path, int length, int repeat) : repeat_(repeat) {
  if (path.keys().size() < 2) throw Error("walkthrough: the camera path has no keys");
  if (repeat < 1)
    throw Error("walkthrough: repeat must be at least 1, got " + std::to_string(repeat));
  // 0 means "the path's own length"; length 1 is a still of the first key.
  if (length < 0)
    throw Error(
        "walkthrough: length must be a positive number of frames (0: the path's own), "
        "got " +
        std::to_string(length));
  path_ = length > 0 ? retimed(path, length) : std::move(path);
  single_ = length > 0 ? length : path_.frame_count();
  const std::int64_t total = std::int64_t{repeat} * (single_ - 1) + 1;
  if (total > std::numeric_limits<int>::max())
    throw Error("walkthrough: " + std::to_string(total) +
                " frames is more than this program can count");
  frames_ = static_cast<int>(total);
}

double Walkthrough::path_frame(int frame) const {
  if (frame < 0 || frame >= frames_)
    throw Error("walkthrough: frame " + std::to_string(frame) + " is outside 0.." +
                std::to_string(frames_ - 1));
  if (single_ == 1) return 0.0;
  // Forth and back: a triangle wave of period 2 (F - 1), so turns repeat no frame twice.
  const std::int64_t period = 2 * std::int64_t{single_ - 1};
  std::int64_t p = frame % period;
  if (p > single_ - 1) p = period - p;
  return static_cast<double>(p);
}

CameraPath default_path(const Imath::Box3f& bounds, const V3d& up_hint) {
  if (bounds.isEmpty()) throw Error("default path: the scene's bounds are empty");
  const V3d lo(bounds.min.x, bounds.min.y, bounds.min.z),
      hi(bounds.max.x, bounds.max.y, bounds.max.z);
  if (!finite(lo) || !finite(hi))
    throw Error("default path: the scene's bounds are not finite");
  // Axes of the walk: vertical u, walking direction w (the viewer looks toward -w), side
  // x. y-up walks toward -z from the +z side (OBJ convention); z-up toward +y from the -y
  // side, which read_obj's rotation (x, y, z) -> (x, z, -y) turns into the same walk.
  const bool z_up = std::abs(up_hint.z) > std::abs(up_hint.y);
  const V3d u = z_up ? V3d(0, 0, 1) : V3d(0, 1, 0);
  const V3d w = z_up ? V3d(0, -1, 0) : V3d(0, 0, 1);
  const V3d side(1, 0, 0);
  const V3d size = hi - lo, center = (lo + hi) * 0.5;
  const double height = size.dot(u), depth = std::abs(size.dot(w));
  const double extent = std::max({size.x, size.y, size.z});
  const double unit = extent > 0 ? extent : 1.0;  // a point-sized box still gets a camera

  // Eye at 45 % of the height; a flat box gets lifted above its plane so it is not seen
  // edge-on.
  const double lift = height > 1e-6 * unit ? 0.45 * height : 0.1 * unit;
  const V3d base = center + u * ((lo.dot(u) + lift) - center.dot(u));
  const double yaw_deg[] = {5.0, 0.0, -5.0, -10.0};  // a gentle turn from left to right
  const double frames[] = {0.0, 20.0, 40.0, 59.0};   // 60 frames, 2 s at 30 fps
  const double look = 0.5 * unit;
  std::vector<PathKey> keys;
  for (int k = 0; k < 4; ++k) {
    const double along = 0.40 + (0.15 - 0.40) * frames[k] / frames[3];
    const double yaw = yaw_deg[k] * std::numbers::pi / 180.0;
    const V3d dir = -w * std::cos(yaw) - side * std::sin(yaw);
    PathKey key;
    key.frame = frames[k];
    key.eye = base + w * (along * depth);
    key.target = key.eye + dir * look;
    key.up = u;
    key.fov = 60.0;
    keys.push_back(key);
  }
  return CameraPath(std::move(keys), 30.0, "default path");
}

}  // namespace wt
