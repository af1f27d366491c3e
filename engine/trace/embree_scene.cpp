#include "engine/trace/embree_scene.hpp"

#include "budgets/memory_account.hpp"
#include "engine/util/error.hpp"

#include <cstring>

namespace wt {

struct EmbreeCallbacks {
  static void error(void* user, RTCError code, const char* message) {
    auto* self = static_cast<EmbreeScene*>(user);
    if (self->error_.empty())
      self->error_ = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                     (message ? message : "");
  }
  // Embree calls this before (post = false) each allocation and after each free;
  // returning false makes the allocation fail with RTC_ERROR_OUT_OF_MEMORY.
  static bool memory(void* user, ssize_t bytes, bool /*post*/) {
    auto* self = static_cast<EmbreeScene*>(user);
    if (self->account_) {
      if (bytes > 0 && !self->account_->reserve(bytes)) return false;
      if (bytes < 0) self->account_->release(-bytes);
    }
    const long long now = self->current_.fetch_add(bytes) + bytes;
    long long seen = self->build_peak_.load();
    while (now > seen && !self->build_peak_.compare_exchange_weak(seen, now)) {
    }
    return true;
  }
};

EmbreeScene::EmbreeScene(const Scene& scene, int threads, MemoryAccount* account)
    : source_(scene), account_(account) {
  const std::string config = "threads=" + std::to_string(threads < 0 ? 0 : threads) +
                             ",set_affinity=0,verbose=0";
  device_ = rtcNewDevice(config.c_str());
  if (!device_)
    throw Error("Embree: cannot create a device (error " +
                std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(device_, &EmbreeCallbacks::error, this);
  rtcSetDeviceMemoryMonitorFunction(device_, &EmbreeCallbacks::memory, this);
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Mesh& m = scene.objects[i];
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), m.positions.size()));
    auto* t = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), m.triangle_count()));
    check("allocating geometry buffers");
    if (!m.positions.empty())
      std::memcpy(v, m.positions.data(), m.positions.size() * sizeof(V3f));
    if (!m.indices.empty())
      std::memcpy(t, m.indices.data(), m.indices.size() * sizeof(unsigned));
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(scene_, g, static_cast<unsigned>(i));
    rtcReleaseGeometry(g);
    check("building geometry");
  }
  rtcCommitScene(scene_);
  check("building the BVH");
  bytes_ = current_.load();
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeScene::check(const char* what) const {
  if (!error_.empty()) throw Error(std::string("Embree, ") + what + ": " + error_);
  if (device_ && rtcGetDeviceError(device_) != RTC_ERROR_NONE)
    throw Error(std::string("Embree, ") + what + ": failed");
}

}  // namespace wt
