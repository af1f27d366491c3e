#pragma once
// Keyframes traced on first use and kept, for tests that drive the segment recursion the
// way the stream's keyframe stage does (each frame traced once).
#include "engine/frame/frame.hpp"
#include "engine/trace/tracer.hpp"

#include <map>

namespace wt::testing {

class KeyframeCache {
 public:
  // Keyframe f with `camera`, traced by `tracer` the first time it is asked for.
  const Frame& get(int f, const Camera& camera, const Tracer& tracer) {
    auto it = keys_.find(f);
    if (it != keys_.end()) return it->second;
    Frame k(f, camera);
    tracer.trace(k);
    return keys_.emplace(f, std::move(k)).first->second;
  }
  void clear() { keys_.clear(); }

 private:
  std::map<int, Frame> keys_;
};

}  // namespace wt::testing
