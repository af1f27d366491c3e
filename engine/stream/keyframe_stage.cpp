#include "engine/stream/keyframe_stage.hpp"

#include "engine/stream/derive_frame.hpp"

#include "engine/util/error.hpp"

#include <chrono>
#include <string>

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

void KeyframeStage::set_capacity(int keyframes) {
  if (keyframes < 0 || keyframes == 1)
    throw Error("keyframe stage: a capacity of " + std::to_string(keyframes) +
                " keyframes (a segment needs its two ends)");
  capacity_ = keyframes;
}

void KeyframeStage::push(int frame) {
  requested_.insert(frame);
  ++traced_;
  if (evicted_.erase(frame) > 0) ++traced_again_;
  requests_.push(frame);
}

bool KeyframeStage::full() const {
  return capacity_ > 0 &&
         held_.size() + requested_.size() >= static_cast<std::size_t>(capacity_);
}

void KeyframeStage::request(int frame) {
  if (held_.count(frame) || requested_.count(frame) || full()) return;
  push(frame);
}

int KeyframeStage::receive() {
  const auto never = [] { return false; };
  std::optional<Result> r = results_.pop(never);
  requested_.erase(r->frame);
  if (r->error) std::rethrow_exception(r->error);
  held_[r->frame] = std::move(r->key);
  return r->frame;
}

bool KeyframeStage::evict_for(int frame) {
  // A trace further ahead than every held keyframe gives up its place once it is in.
  while (!requested_.empty() && *requested_.rbegin() > frame &&
         (held_.empty() || *requested_.rbegin() > held_.rbegin()->first))
    receive();
  auto give_up = [this](std::map<int, std::unique_ptr<TracedKeyframe>>::iterator it) {
    evicted_.insert(it->first);
    held_.erase(it);
    return true;
  };
  if (!held_.empty() && held_.rbegin()->first > frame)
    return give_up(std::prev(held_.end()));
  for (auto it = held_.begin(); it != held_.end() && it->first < frame; ++it)
    if (it->first != last_got_) return give_up(it);
  return false;
}

const TracedKeyframe& KeyframeStage::get(int frame) {
  if (!held_.count(frame) && !requested_.count(frame)) {
    while (full())
      if (!evict_for(frame)) {
        if (requested_.empty())
          throw Error("keyframe stage: no place for keyframe " + std::to_string(frame) +
                      " among " + std::to_string(capacity_));
        receive();
      }
    push(frame);
  }
  while (!held_.count(frame)) receive();
  last_got_ = frame;
  return *held_.at(frame);
}

void KeyframeStage::drop_before(int frame) {
  for (auto it = held_.begin(); it != held_.end();)
    it = it->first < frame ? held_.erase(it) : std::next(it);
  evicted_.erase(evicted_.begin(), evicted_.lower_bound(frame));
}

}  // namespace wt
