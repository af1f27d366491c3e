#include "engine/stream/frame_source.hpp"

#include "engine/util/error.hpp"
#include "engine/warp/middle_frame_records.hpp"

#include <algorithm>
#include "engine/util/timing.hpp"

#include <chrono>
#include <limits>

namespace wt {

namespace {
bool reflects(const Scene& scene, std::uint32_t id) {
  if (id == 0 || id > scene.objects.size()) return false;
  const MaterialClass kind = scene.materials[scene.objects[id - 1].material].kind;
  return kind == MaterialClass::Mirror || kind == MaterialClass::Glass;
}

// `out` as Frame(index, camera) makes it, reusing its planes when they have the size.
void reset_frame(Frame& out, int index, const Camera& camera) {
  if (out.width() != camera.width || out.height() != camera.height ||
      out.color.size() == 0) {
    out = Frame(index, camera);
    return;
  }
  out.index = index;
  out.camera = camera;
  out.color.fill(V3f(0, 0, 0));
  out.depth.fill(std::numeric_limits<float>::infinity());
  out.id.fill(0u);
  out.material.fill(0);
  out.normal.fill(V3f(0, 0, 0));
  out.traced.fill(0);
}
}  // namespace

RenderMode parse_mode(const std::string& word) {
  if (word == "trace") return RenderMode::Trace;
  if (word == "reference") return RenderMode::Reference;
  if (word == "fixed") return RenderMode::Fixed;
  if (word == "hybrid") return RenderMode::Hybrid;
  throw Error("--mode '" + word + "': expected hybrid, fixed, trace or reference");
}

const char* mode_name(RenderMode mode) {
  switch (mode) {
    case RenderMode::Trace: return "trace";
    case RenderMode::Reference: return "reference";
    case RenderMode::Fixed: return "fixed";
    case RenderMode::Hybrid: return "hybrid";
  }
  return "?";
}

FrameSource::FrameSource(RenderMode mode, const Walkthrough& walk, const Tracer& tracer,
                         int width, int height, int key_every,
                         const PlacementOptions& plan, const ViewingConditions& viewing,
                         MemoryAccount* account)
    : mode_(mode),
      walk_(walk),
      tracer_(tracer),
      width_(width),
      height_(height),
      spacing_(walk.frame_count(), key_every),
      placement_(plan),
      viewing_(viewing),
      account_(account) {
  placement_.warp =
      retexturing_warp(tracer_, placement_.warp);  // the analysis warps as derive does
  if (mode_ == RenderMode::Fixed || mode_ == RenderMode::Hybrid) {
    keys_ = std::make_unique<KeyframeStage>(walk_, tracer_, width_, height_, account_);
    workspace_bytes_ = AccountedBytes(
        account_, static_cast<std::int64_t>(derive_working_set_bytes(width_, height_)),
        "the derive workspace (its two warps lent to the segment analysis)");
  }
}

FrameSource::~FrameSource() = default;

void FrameSource::prefetch_after(const Segment& seg) {
  // The next segment serves the frames after seg.b: none where the run ends before.
  if (seg.b + 1 >= walk_.frame_count() || (last_frame_ >= 0 && seg.b >= last_frame_))
    return;
  keys_->request(spacing_.segment_of(seg.b).b);
}

void FrameSource::emit_keyframe(int frame, Frame& out, FrameStats& stats) {
  const TracedKeyframe& key = keys_->get(frame);
  copy_frame(key.frame, out);  // planes of one size reuse the slot's buffers
  stats.key = true;
  stats.traced = stats.pixels;
  stats.trace_seconds += key.trace_seconds;
  stats.primary_rays += key.primary_rays;
}

void FrameSource::derive(int frame, const SegmentAnalysis* leaf, const Segment& seg,
                         Frame& out, FrameStats& stats) {
  stats.key = false;
  const Frame& a = keys_->get(seg.a).frame;
  if (leaf && leaf->camera_at_rest) {
    copy_frame(a, out);  // the camera rests: the keyframe is the frame
    out.index = frame;
    out.traced.fill(0);
    stats.reused = true;
    return;
  }
  const Frame& b = keys_->get(seg.b).frame;
  DeriveOptions options;
  if (leaf) options.retrace_objects = leaf->retrace_objects;
  options.keyframe_shading = keyframe_shading_;
  options.trace_edges = trace_edges_;
  options.traced_from_keyframes = traced_from_keyframes_;
  options.middle = leaf ? middle_.get() : nullptr;
  options.middle_reflections = leaf ? middle_reflections_.get() : nullptr;
  DeriveStats ds;
  reset_frame(out, frame, walk_.camera(frame, width_, height_));
  derive_frame(a, b, tracer_, out, options, &ds, &workspace_);
  stats.traced = ds.traced;
  stats.holes = ds.holes;
  stats.objects = ds.objects;
  stats.unseen = ds.unseen;
  stats.edges = ds.edges;
  stats.from_keyframes = ds.from_keyframes;
  stats.from_middle = ds.from_middle;
  stats.secondary_hits = ds.secondary_hits;
  stats.secondary_hits_from_keyframes = ds.secondary_hits_from_keyframes;
  stats.secondary_hits_from_reflections = ds.secondary_hits_from_reflections;
  stats.secondary_hits_from_middle = ds.secondary_hits_from_middle;
  stats.warp_seconds += ds.warp_seconds;
  stats.blend_seconds += ds.blend_seconds;
  stats.trace_seconds += ds.trace_seconds;
}

void FrameSource::prepare_middle(const SegmentAnalysis& leaf, Frame& out,
                                 FrameStats& stats) {
  const Segment& seg = leaf.segment;
  const int m = seg.middle();
  if (!middle_shading_ || !keyframe_shading_ || leaf.camera_at_rest || m <= seg.a ||
      m >= seg.b)
    return;
  // What the keyframes did not see is traced, and of the re-traced objects the mirrors
  // and glass, for the diffuse hits of their rays (a glossy pixel is view-dependent: no
  // record of it serves another frame).
  DeriveOptions options;
  options.keyframe_shading = keyframe_shading_;
  options.trace_edges = trace_edges_;  // its traced edges shade the other frames' too
  options.traced_from_keyframes = traced_from_keyframes_;
  SecondaryHits hits;
  for (const std::uint32_t id : leaf.retrace_objects)
    if (reflects(tracer_.scene(), id)) options.retrace_objects.push_back(id);
  if (!options.retrace_objects.empty()) {
    options.secondary_hits = &hits;
    options.max_secondary_hits = middle_frame_reflection_cap(width_, height_);
  }
  DeriveStats ds;
  reset_frame(out, m, walk_.camera(m, width_, height_));
  derive_frame(keys_->get(seg.a).frame, keys_->get(seg.b).frame, tracer_, out, options,
               &ds, &workspace_);
  middle_ = std::make_unique<KeyframeReflections>(
      middle_frame_records(out, tracer_.scene(), tracer_.options().prefilter_textures,
                           middle_frame_record_cap(width_, height_)));
  if (!hits.empty())
    middle_reflections_ = std::make_unique<KeyframeReflections>(std::move(hits));
  stats.middle_traced = ds.traced;
  stats.warp_seconds += ds.warp_seconds;
  stats.blend_seconds += ds.blend_seconds;
  stats.trace_seconds += ds.trace_seconds;
}

void FrameSource::render_fixed(int frame, Frame& out, FrameStats& stats) {
  const Segment seg = spacing_.segment_of(frame);
  keys_->drop_before(seg.a);  // first: their places go to the traces asked for next
  keys_->request(seg.a);
  keys_->request(seg.b);
  prefetch_after(seg);
  if (spacing_.is_keyframe(frame)) return emit_keyframe(frame, out, stats);
  derive(frame, nullptr, seg, out, stats);
}

void FrameSource::render_hybrid(int frame, Frame& out, FrameStats& stats) {
  const Segment initial = spacing_.segment_of(frame);
  if (!recursion_ || recursion_->initial().a != initial.a ||
      recursion_->initial().b != initial.b) {
    keys_->drop_before(initial.a);
    keys_->request(initial.a);
    keys_->request(initial.b);
    prefetch_after(initial);
    if (!metric_ && initial.b - initial.a >= 2) {
      metric_bytes_ = AccountedBytes(
          account_,
          static_cast<std::int64_t>(analysis_beyond_derive_bytes(
              width_, height_, metric_threads_, placement_.expected_share)),
          "the metric and the segment analysis (in turn with the warps' scratch; "
          "between analyses a segment's middle-frame records)");
      metric_ = std::make_unique<AnimationQualityMetric>(width_, height_, viewing_,
                                                         metric_threads_);
    }
    recursion_ = std::make_unique<SegmentRecursion>(
        initial, [this](int f) -> const Frame& { return keys_->get(f).frame; },
        [this](int f) { return walk_.camera(f, width_, height_); }, walk_.frame_count(),
        metric_.get(), placement_, &workspace_.warps);
    leaf_.reset();
  }
  // The leaf that holds the frame: a leaf [a, b] covers a .. b - 1, its b starts the
  // next.
  while (!leaf_ || frame >= leaf_->segment.b) {
    middle_.reset();  // their bytes go back to the analyses that come next
    middle_reflections_.reset();
    const std::size_t before = stats.decisions.size();
    std::optional<SegmentAnalysis> next = recursion_->next_leaf(&stats.decisions);
    for (std::size_t i = before; i < stats.decisions.size(); ++i) {
      stats.aqm_seconds += stats.decisions[i].aqm_seconds;
      stats.warp_seconds += stats.decisions[i].warp_seconds;
    }
    if (!next) break;
    leaf_ = std::move(next);
    keys_->drop_before(leaf_->segment.a);
    middle_pending_ = true;
  }
  if (frame == leaf_->segment.a || frame == leaf_->segment.b)
    return emit_keyframe(frame, out, stats);
  stats.segment = *leaf_;
  if (middle_pending_) {
    middle_pending_ = false;
    prepare_middle(*leaf_, out, stats);
  }
  derive(frame, &*leaf_, leaf_->segment, out, stats);
}

void FrameSource::render(int frame, Frame& out, FrameStats& stats) {
  stats = FrameStats{};
  stats.pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  if (mode_ == RenderMode::Hybrid) return render_hybrid(frame, out, stats);
  if (mode_ == RenderMode::Fixed) return render_fixed(frame, out, stats);
  reset_frame(out, frame, walk_.camera(frame, width_, height_));
  const auto t0 = std::chrono::steady_clock::now();
  stats.primary_rays =
      (mode_ == RenderMode::Reference ? tracer_.trace_reference(out) : tracer_.trace(out))
          .primary_rays;
  stats.trace_seconds = seconds_since(t0);
  stats.traced = stats.pixels;
}

}  // namespace wt
