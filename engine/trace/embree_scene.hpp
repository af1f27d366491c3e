#pragma once
// The scene's Embree device and BVH: one triangle geometry per object, geometry id =
// object index (so object id = geometry id + 1). Errors from Embree become wt::Error.
#include "engine/scene/scene.hpp"

#include <embree3/rtcore.h>

#include <atomic>
#include <string>

namespace wt {

class MemoryAccount;

class EmbreeScene {
 public:
  // threads: Embree's build threads (0 = all cores). account: counts the BVH's bytes
  // through rtcSetDeviceMemoryMonitorFunction and may refuse them (cap); may be null.
  EmbreeScene(const Scene& scene, int threads, MemoryAccount* account);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene handle() const { return scene_; }
  const Scene& scene() const { return source_; }
  // Bytes the BVH and its geometry buffers hold after the build (as counted).
  long long bytes() const { return bytes_; }
  long long build_peak_bytes() const { return build_peak_.load(); }

 private:
  void check(const char* what) const;

  const Scene& source_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  MemoryAccount* account_ = nullptr;
  long long bytes_ = 0;
  std::atomic<long long> build_peak_{0};  // Embree builds on several threads
  std::atomic<long long> current_{0};
  std::string error_;

  friend struct EmbreeCallbacks;
};

}  // namespace wt
