#include "engine/plan/key_spacing.hpp"

#include "engine/util/error.hpp"

#include <string>

namespace wt {

KeySpacing::KeySpacing(int frame_count, int spacing)
    : frames_(frame_count), spacing_(spacing) {
  if (frame_count < 1) throw Error("a walkthrough needs at least one frame");
  if (spacing < 1)
    throw Error("--key-every " + std::to_string(spacing) + ": must be at least 1");
}

std::vector<int> KeySpacing::keyframes() const {
  std::vector<int> k;
  for (int f = 0; f < frames_; f += spacing_) k.push_back(f);
  if (k.back() != frames_ - 1) k.push_back(frames_ - 1);
  return k;
}

bool KeySpacing::is_keyframe(int frame) const {
  return frame % spacing_ == 0 || frame == frames_ - 1;
}

Segment KeySpacing::segment_of(int frame) const {
  const int last = frames_ - 1;
  if (frame >= last) {
    // The last frame ends the last segment.
    const int a = last == 0 ? 0 : ((last - 1) / spacing_) * spacing_;
    return {a, last};
  }
  const int a = (frame / spacing_) * spacing_;
  const int b = a + spacing_ < last ? a + spacing_ : last;
  return {a, b};
}

}  // namespace wt
