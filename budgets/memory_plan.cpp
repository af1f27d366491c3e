#include "budgets/memory_plan.hpp"

#include "budgets/byte_size.hpp"
#include "engine/util/error.hpp"

#include <algorithm>

namespace wt {

std::int64_t MemoryPlan::phase_bytes(MemoryPhase phase) const {
  std::int64_t sum = 0;
  for (const MemoryItem& i : items)
    if (i.phase == phase) sum += i.bytes;
  return sum;
}

std::int64_t MemoryPlan::total() const {
  return phase_bytes(MemoryPhase::Always) +
         std::max(phase_bytes(MemoryPhase::SetUp), phase_bytes(MemoryPhase::Frames));
}

std::int64_t MemoryPlan::accounted() const { return total() - kProgramBaselineBytes; }

std::string MemoryPlan::describe() const {
  std::string text;
  for (const MemoryItem& i : items)
    text +=
        "    " + format_bytes(i.bytes) + "  " + i.what +
        (i.phase == MemoryPhase::SetUp ? " (set-up only, freed before the first frame)"
                                       : "") +
        "\n";
  text += "    " + format_bytes(total()) + "  in all";
  if (phase_bytes(MemoryPhase::SetUp) > 0)
    text += " (the set-up's and the frames' items share their bytes: " +
            format_bytes(phase_bytes(MemoryPhase::SetUp)) + " before the first frame, " +
            format_bytes(phase_bytes(MemoryPhase::Frames)) + " after)";
  return text;
}

int keyframes_pending(int key_every) {
  int depth = 0;
  for (int length = std::max(key_every, 1); length > 2; length = (length + 1) / 2)
    ++depth;
  return depth + 2;
}

namespace {

int keyframes_wanted(const RunShape& s) {
  if (!s.keyframes) return 0;
  return std::max((s.recursion ? keyframes_pending(s.key_every) : 2) + 1,
                  kKeyframesTracingAhead);
}

// The plan holding `keyframes_held` keyframes; `slack` 1: a frame pool of the window, one
// frame rendered and one written, two output jobs and the metric on two threads; 0: one
// frame besides the window (the source waits for the writer), one output job (the
// filter waits for it) and the metric on one thread.
MemoryPlan plan_holding(const RunShape& s, int keyframes_held, int slack) {
  MemoryPlan plan;
  plan.window_frames = 2 * s.halo + 1;
  plan.pool_frames = plan.window_frames + 1 + slack;
  plan.output_jobs = 1 + slack;
  plan.metric_threads = 1 + slack;
  plan.keyframes_wanted = keyframes_wanted(s);
  plan.keyframes_held = keyframes_held;
  auto add = [&](std::string what, std::int64_t bytes,
                 MemoryPhase phase = MemoryPhase::Frames) {
    if (bytes > 0) plan.items.push_back({std::move(what), bytes, phase});
  };
  const auto always = MemoryPhase::Always;
  add("program, libraries, thread stacks", kProgramBaselineBytes, always);
  add("scene geometry", s.scene_bytes, always);
  add("BVH (build peak, upper bound)", s.bvh_bytes, always);
  add("light samples and indirect light", s.lighting_bytes, always);
  add("texture maps: tile cache (capped), tables, OpenImageIO's libraries",
      s.texture_bytes, always);
  add("lighting set-up: gather hits and bounce buffers",
      s.lighting_setup_bytes - s.lighting_bytes, MemoryPhase::SetUp);
  add("frame pool: " + std::to_string(plan.pool_frames) + " frames (window of " +
          std::to_string(plan.window_frames) +
          (slack > 0 ? ", one rendered, one written)"
                     : ", one rendered or written: the source waits for the writer)"),
      plan.pool_frames * s.frame_bytes);
  add("keyframes held: " + std::to_string(plan.keyframes_held) +
          (plan.keyframes_held < kKeyframesTracingAhead
               ? " of the " + std::to_string(plan.keyframes_wanted) +
                     " the recursion may need (none traced ahead: the source waits for "
                     "each trace; splits trace the pending ones again)"
           : plan.keyframes_held < plan.keyframes_wanted
               ? " of the " + std::to_string(plan.keyframes_wanted) +
                     " the recursion may need (deeper splits trace the pending ones "
                     "again)"
               : ""),
      plan.keyframes_held * (s.keyframe_bytes > 0 ? s.keyframe_bytes : s.frame_bytes));
  if (s.keyframes)
    add("tracing a keyframe: its mirror and glass rays' hits (a band of tiles), their "
        "sort",
        s.keyframe_trace_bytes);
  if (s.keyframes)
    add(s.recursion ? "deriving a frame (two warps, blend; the segment analysis borrows "
                      "the warps)"
                    : "deriving a frame (two warps, blend)",
        s.derive_bytes);
  if (s.recursion)
    add(slack > 0
            ? "segment analysis and the metric (besides the warps, in turn with "
              "their scratch; between analyses a segment's middle-frame records)"
            : "segment analysis and the metric on one thread (besides the warps, in "
              "turn with their scratch; between analyses a segment's middle-frame "
              "records)",
        s.analysis_bytes - (slack > 0 ? 0 : s.metric_thread_bytes));
  add("filter workspace", s.filter_bytes);
  add("output: " + std::to_string(plan.output_jobs) +
          (plan.output_jobs == 1 ? " job" : " jobs") + " in flight, the writers' buffers",
      plan.output_jobs * s.output_bytes + s.writer_bytes);
  return plan;
}

}  // namespace

MemoryPlan plan_memory(const RunShape& s, std::int64_t budget_bytes) {
  const auto fits = [&](const MemoryPlan& p) {
    return budget_bytes <= 0 || p.total() <= budget_bytes;
  };
  // Keyframes first (a re-trace is paid only where a segment splits deep), then the
  // frame and output slack (the stages' overlap, paid at every frame).
  MemoryPlan plan = plan_holding(s, keyframes_wanted(s), 1);
  while (!fits(plan) && plan.keyframes_held > kKeyframesTracingAhead)
    plan = plan_holding(s, plan.keyframes_held - 1, 1);
  if (!fits(plan)) plan = plan_holding(s, plan.keyframes_held, 0);
  if (!fits(plan)) plan = minimum_memory(s);
  return plan;
}

MemoryPlan minimum_memory(const RunShape& s) {
  return plan_holding(s, s.keyframes ? kMinKeyframesHeld : 0, 0);
}

std::int64_t texture_cache_bytes(std::int64_t budget_bytes) {
  return std::clamp<std::int64_t>(budget_bytes / 16, std::int64_t{8} << 20,
                                  std::int64_t{256} << 20);
}

void require_budget(const MemoryPlan& plan, std::int64_t budget_bytes) {
  if (budget_bytes >= plan.total()) return;
  throw Error("--memory " + format_bytes(budget_bytes) +
              " is below the minimum of this run, " + std::to_string(plan.total()) +
              " bytes (" + format_bytes(plan.total()) + "):\n" + plan.describe());
}

}  // namespace wt
