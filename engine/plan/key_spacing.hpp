#pragma once
// The spacing rule of INTERFACE.md, shared by --mode fixed and the hybrid's initial
// segments: keyframes at 0, N, 2N, ... and the last frame always; a segment [a, b] has
// its middle at m = a + floor((b - a) / 2) and is never split when b - a <= 2.
#include <vector>

namespace wt {

struct Segment {
  int a = 0, b = 0;  // keyframes; a == b only for a one-frame walkthrough
  int middle() const { return a + (b - a) / 2; }
  bool splittable() const { return b - a > 2; }
};

class KeySpacing {
 public:
  // frame_count >= 1, spacing >= 1; throws wt::Error otherwise.
  KeySpacing(int frame_count, int spacing);
  std::vector<int> keyframes() const;
  bool is_keyframe(int frame) const;
  // The initial segment that holds frame (a keyframe starts the segment that follows it,
  // the last frame ends the last segment).
  Segment segment_of(int frame) const;
  int frame_count() const { return frames_; }
  int spacing() const { return spacing_; }

 private:
  int frames_, spacing_;
};

}  // namespace wt
