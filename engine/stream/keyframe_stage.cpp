#include "engine/stream/keyframe_stage.hpp"

#include "engine/stream/derive_frame.hpp"

#include "engine/util/error.hpp"

#include <chrono>

namespace wt {

KeyframeStage::KeyframeStage(const Walkthrough& walk, const Tracer& tracer, int width,
                             int height, MemoryAccount* account)
    : walk_(walk),
      tracer_(tracer),
      width_(width),
      height_(height),
      account_(account),
      thread_([this] { run(); }) {}

KeyframeStage::~KeyframeStage() {
  quit_ = true;
  thread_.join();
}

void KeyframeStage::run() {
  const auto quit = [this] { return quit_.load(); };
  while (auto frame = requests_.pop(quit)) {
    Result r;
    r.frame = *frame;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      auto key = std::make_unique<TracedKeyframe>();
      const bool reflections = reflections_ && tracer_.scene().has_mirrors_or_glass();
      key->bytes = AccountedBytes(
          account_,
          static_cast<std::int64_t>(keyframe_bytes(width_, height_, reflections)),
          "a keyframe");
      key->frame = Frame(*frame, walk_.camera(*frame, width_, height_));
      SecondaryHits hits;
      // Its tiles' hits while a band of them waits to join the list, then their sort
      // (this scope ends after both).
      const AccountedBytes tracing(
          account_,
          reflections ? static_cast<std::int64_t>(keyframe_trace_bytes(width_, height_))
                      : 0,
          "a keyframe's mirror and glass hits in trace");
      key->primary_rays = tracer_
                              .trace(key->frame, reflections ? &hits : nullptr,
                                     keyframe_reflections_cap(width_, height_))
                              .primary_rays;
      if (reflections)
        key->frame.reflections =
            std::make_shared<const KeyframeReflections>(std::move(hits));
      // What every warp of the keyframe carries, once (on this stage's thread).
      warp_shading(key->frame, retexturing_warp(tracer_), key->frame.shading);
      key->trace_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.key = std::move(key);
    } catch (...) {
      r.error = std::current_exception();
    }
    busy_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::steady_clock::now() - t0)
                    .count();
    results_.push(std::move(r));
  }
}

void KeyframeStage::request(int frame) {
  if (held_.count(frame) || !requested_.insert(frame).second) return;
  requests_.push(frame);
}

const TracedKeyframe& KeyframeStage::get(int frame) {
  if (auto it = held_.find(frame); it != held_.end()) return *it->second;
  request(frame);
  const auto never = [] { return false; };
  for (;;) {
    std::optional<Result> r = results_.pop(never);
    requested_.erase(r->frame);
    if (r->error) std::rethrow_exception(r->error);
    auto& slot = held_[r->frame];
    slot = std::move(r->key);
    if (r->frame == frame) return *slot;
  }
}

void KeyframeStage::drop_before(int frame) {
  for (auto it = held_.begin(); it != held_.end();)
    it = it->first < frame ? held_.erase(it) : std::next(it);
}

}  // namespace wt
