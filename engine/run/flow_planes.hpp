#pragma once
// A frame's pixel flow as the EXR channels of INTERFACE.md: forward.u/v, backward.u/v
// (displacement in pixels, target minus source, 0 where invalid) and forward.valid,
// backward.valid (1 or 0).
#include "engine/warp/pixel_flow.hpp"
#include "io/exr_io.hpp"

namespace wt {

class FlowPlanes {
 public:
  explicit FlowPlanes(const FrameFlow& flow) {
    fill(flow.forward, fu_, fv_, fvalid_), fill(flow.backward, bu_, bv_, bvalid_);
  }
  // The planes must outlive the write.
  void add_to(ExrWriteOptions& o) const {
    o.extra["forward.u"] = &fu_;
    o.extra["forward.v"] = &fv_;
    o.extra["forward.valid"] = &fvalid_;
    o.extra["backward.u"] = &bu_;
    o.extra["backward.v"] = &bv_;
    o.extra["backward.valid"] = &bvalid_;
  }

 private:
  static void fill(const PixelFlow& f, Plane<float>& u, Plane<float>& v,
                   Plane<float>& valid) {
    u = Plane<float>(f.offset.width(), f.offset.height());
    v = Plane<float>(f.offset.width(), f.offset.height());
    valid = Plane<float>(f.offset.width(), f.offset.height());
    for (std::size_t i = 0; i < u.size(); ++i) {
      const bool ok = f.valid[i] != 0;
      u[i] = ok ? f.offset[i].x : 0.0f;
      v[i] = ok ? f.offset[i].y : 0.0f;
      valid[i] = ok ? 1.0f : 0.0f;
    }
  }
  Plane<float> fu_, fv_, fvalid_, bu_, bv_, bvalid_;
};

}  // namespace wt
