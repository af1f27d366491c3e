#include "engine/plan/segment_analysis.hpp"

#include "engine/filter/coverage_antialiasing.hpp"
#include "engine/warp/blend.hpp"
#include "engine/warp/depth_test.hpp"
#include "engine/warp/forward_warp.hpp"
#include "engine/warp/middle_frame_records.hpp"
#include "engine/warp/pixel_flow.hpp"

#include <algorithm>
#include "engine/util/parallel.hpp"
#include "engine/util/timing.hpp"

#include <chrono>
#include <map>
#include <memory>

namespace wt {

namespace {

// Marks every pixel within `radius` (a square) of a set pixel.
Plane<std::uint8_t> dilate(const Plane<std::uint8_t>& mask, int radius) {
  const int w = mask.width(), h = mask.height();
  Plane<std::uint8_t> rows(w, h), out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (mask(x, y))
        for (int dx = std::max(0, x - radius); dx <= std::min(w - 1, x + radius); ++dx)
          rows(dx, y) = 1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (rows(x, y))
        for (int dy = std::max(0, y - radius); dy <= std::min(h - 1, y + radius); ++dy)
          out(x, dy) = 1;
  return out;
}

V3f nonnegative(const V3f& c) {
  return {std::max(c.x, 0.0f), std::max(c.y, 0.0f), std::max(c.z, 0.0f)};
}

// The glossy pixels of the two images the metric compares at m, as the derived frame
// and m's own image would show their highlights: image_a takes the blend's highlight
// (both keyframes' mixed as the blend mixes their colours, blend_pick, else the one it
// takes), image_b m's own, each in place of the highlight its warp carries. The
// highlights are predicted without shadows, so where a keyframe's highlight was
// shadowed the comparison is off by what the shadow hid (either way); a highlight that
// neither keyframe shows at all is predicted where m shows it. time: m between a (0) and
// b (1). `expected` (may be null: analyse_segment's third image) gets the blend of the
// diffuse parts with the blend's highlight. Rows in parallel (each pixel on its own).
void compare_highlights(const WarpedImage& wa, const WarpedImage& wb,
                        const Plane<std::uint8_t>& holes, const Camera& camera_a,
                        const Camera& camera_b, const Camera& camera_m, float time,
                        const decltype(PlacementOptions::highlight)& highlight,
                        const DepthTolerance& tolerance, int threads, Plane<V3f>& image_a,
                        Plane<V3f>& image_b, Plane<V3f>* expected) {
  const int w = camera_m.width, h = camera_m.height;
  auto eye = [](const Camera& c) {
    return V3f(static_cast<float>(c.eye.x), static_cast<float>(c.eye.y),
               static_cast<float>(c.eye.z));
  };
  const V3f eyes[3] = {eye(camera_a), eye(camera_b), eye(camera_m)};
  parallel_for(h, threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                            static_cast<std::size_t>(x);
      if (holes[i]) continue;
      const BlendPick k = blend_pick(wa, wb, i, 1.0f - time, time, tolerance);
      const WarpedImage& near = *k.pick;
      if (static_cast<MaterialClass>(near.material[i]) != MaterialClass::Glossy) continue;
      const Imath::V3d pd = camera_m.unproject(x + 0.5, y + 0.5, near.depth[i]);
      const V3f p(static_cast<float>(pd.x), static_cast<float>(pd.y),
                  static_cast<float>(pd.z));
      const std::uint32_t id = near.id[i];
      const V3f& n = near.normal[i];
      V3f predicted[3];
      highlight(id, p, n, eyes, predicted);
      const V3f &ha = predicted[0], &hb = predicted[1], &hm = predicted[2];
      // What each image carries now (a pixel one warp misses holds the other's colour).
      const bool ca = wa.covered[i] != 0, cb = wb.covered[i] != 0;
      const V3f carried_a = ca ? ha : hb, carried_b = cb ? hb : ha;
      const V3f blended =
          k.mixed ? ha * k.weight_a + hb * (1.0f - k.weight_a) : (&near == &wa ? ha : hb);
      image_a[i] = nonnegative(image_a[i] - carried_a + blended);
      image_b[i] = nonnegative(image_b[i] - carried_b + hm);
      // The derived frame: the blend of the two diffuse parts, and the blend's
      // highlight whole.
      if (expected) {
        const V3f da = image_a[i] - blended, db = image_b[i] - hm;
        const float wt = k.mixed ? k.weight_a : 0.5f;  // as analyse_segment's
        const V3f diffuse = da * wt + db * (1.0f - wt);
        (*expected)[i] = nonnegative(diffuse + blended);
      }
    }
  });
}
}  // namespace

std::vector<std::uint32_t> select_objects(const Plane<float>& p,
                                          const Plane<std::uint32_t>& id,
                                          const Plane<std::uint8_t>& material,
                                          const Plane<std::uint8_t>& ignore,
                                          const PlacementOptions& options) {
  const int w = p.width(), h = p.height();
  struct Count {
    std::size_t pixels = 0, above_1jnd = 0, largest_group = 0, masked = 0;
  };
  std::map<std::uint32_t, Count> objects;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (id[i] == 0 || !is_view_dependent(static_cast<MaterialClass>(material[i])))
      continue;
    Count& c = objects[id[i]];
    if (ignore[i]) {
      ++c.masked;
      continue;
    }
    ++c.pixels;
    if (p[i] >= 0.75f) ++c.above_1jnd;
  }
  // 8-connected groups of an object's pixels above 2 JND.
  Plane<std::uint8_t> seen(w, h);
  std::vector<int> stack;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t obj = id(x, y);
      if (seen(x, y) || ignore(x, y) || p(x, y) < 0.9375f || !objects.count(obj))
        continue;
      std::size_t size = 0;
      stack.assign(1, y * w + x);
      seen(x, y) = 1;
      while (!stack.empty()) {
        const int k = stack.back();
        stack.pop_back();
        ++size;
        const int cx = k % w, cy = k / w;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = cx + dx, ny = cy + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h || seen(nx, ny)) continue;
            if (id(nx, ny) != obj || ignore(nx, ny) || p(nx, ny) < 0.9375f) continue;
            seen(nx, ny) = 1;
            stack.push_back(ny * w + nx);
          }
      }
      Count& c = objects[obj];
      c.largest_group = std::max(c.largest_group, size);
    }
  std::vector<std::uint32_t> selected;
  for (const auto& [obj, c] : objects)
    if (c.largest_group >= static_cast<std::size_t>(options.min_group) ||
        static_cast<double>(c.above_1jnd) >
            options.object_share * static_cast<double>(c.pixels) ||
        static_cast<double>(c.masked) >
            options.unjudged_share * static_cast<double>(c.pixels + c.masked))
      selected.push_back(obj);
  return selected;  // std::map iterates in id order: sorted
}

std::size_t analysis_working_set_bytes(int width, int height, bool expected_share) {
  const std::size_t n =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t images = expected_share ? 3 : 2;  // the two warps', the expected one
  // Beside the warps (whose colours and normals hold the two images, resolved or not):
  // the expected image (resolved, and before), m's depth, id, material and holes.
  const std::size_t own_images = images - 2;
  // In turn: the resolve's bands (m's planes are lent to it), which resolve the images
  // at once; m's flow, gone once it gives the velocity.
  const std::size_t resolve =
      coverage_working_set_bytes(width, height, static_cast<int>(images));
  const std::size_t flow = n * (2 * sizeof(V2f) + 2 * sizeof(std::uint8_t));
  return n * (2 * own_images * sizeof(V3f) + sizeof(float) + sizeof(std::uint32_t) +
              2 * sizeof(std::uint8_t)) +
         n * sizeof(V2f) +        // m's velocity
         2 * n * sizeof(float) +  // the probability map and the dilated masks
         std::max(resolve, flow);
}

std::size_t analysis_beyond_derive_bytes(int width, int height, int metric_threads,
                                         bool expected_share) {
  const std::size_t resident = AnimationQualityMetric::resident_bytes(width, height);
  const std::size_t in_turn =
      AnimationQualityMetric::working_set_bytes(width, height, metric_threads) -
      resident + analysis_working_set_bytes(width, height, expected_share);
  const std::size_t freed = WarpWorkspace::bytes_for(width, height, true);
  // Between the analyses, while a segment is derived, its middle frame's records take
  // their place.
  return resident + std::max(in_turn > freed ? in_turn - freed : 0,
                             middle_frame_records_bytes(width, height));
}

SegmentAnalysis analyse_segment(const Segment& segment, const Frame& key_a,
                                const Frame& key_b, const Camera& camera_m,
                                const Camera* camera_before, const Camera* camera_after,
                                AnimationQualityMetric& metric,
                                const PlacementOptions& options, WarpPair* warps) {
  SegmentAnalysis r;
  r.segment = segment;
  if (same_pose(key_a.camera, camera_m) && same_pose(key_b.camera, camera_m)) {
    r.camera_at_rest = true;  // nothing moves: every frame is the keyframe
    return r;
  }
  auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<WarpPair> own;
  WarpPair& pair = warps ? *warps : *(own = std::make_unique<WarpPair>());
  warp(key_a, camera_m, pair.from_a, options.warp, &pair.scratch);
  warp(key_b, camera_m, pair.from_b, options.warp, &pair.scratch);
  // The analysis runs once a segment, between the derived frames' warps: the warps'
  // scratch and the metric's take turns (the next warp allocates its scratch again).
  pair.scratch.release();
  WarpedImage &wa = pair.from_a, &wb = pair.from_b;
  // Frame m is never traced: its planes come from the warps (the nearer surface where
  // both cover a pixel). A pixel one warp covers is copied into the other (not a
  // difference); a pixel neither covers is a hole, equal in both and masked. The two
  // images take the place of the warps' colours, which nothing reads after them (the
  // next warp writes every pixel again).
  const int w = camera_m.width, h = camera_m.height;
  Plane<V3f>&image_a = wa.color, &image_b = wb.color;
  Plane<float> depth(w, h, std::numeric_limits<float>::infinity());
  Plane<std::uint32_t> id(w, h);
  Plane<std::uint8_t> material(w, h), holes(w, h);
  std::size_t hole_count = 0;
  for (std::size_t i = 0; i < image_a.size(); ++i) {
    const bool ca = wa.covered[i] != 0, cb = wb.covered[i] != 0;
    if (shown_by_neither(wa, wb, i, DepthTolerance{})) {
      holes[i] = 1;
      ++hole_count;
      image_a[i] = image_b[i] = V3f(0, 0, 0);
      continue;
    }
    const bool take_a = ca && (!cb || wa.depth[i] <= wb.depth[i]);
    const WarpedImage& near = take_a ? wa : wb;
    const V3f from_a = wa.color[i], from_b = wb.color[i];
    image_a[i] = ca ? from_a : from_b;
    image_b[i] = cb ? from_b : from_a;
    depth[i] = near.depth[i];
    id[i] = near.id[i];
    material[i] = near.material[i];
  }
  r.hole_share = static_cast<double>(hole_count) / static_cast<double>(image_a.size());
  const int span = key_b.index - key_a.index;
  const float time = span != 0 ? static_cast<float>(segment.middle() - key_a.index) /
                                     static_cast<float>(span)
                               : 0.5f;
  // The planner's estimate of what the viewer will see: the derived frame is the blend
  // of the two warps, which mixes them where both show one surface (by the time and
  // confidence weights: about half way) and takes the nearer one elsewhere. If each
  // warp's error is its own, the blend's is about its distance from either warp: about
  // half their difference, not their whole difference (what the split decision
  // compares, as the paper).
  Plane<V3f> expected;
  if (options.expected_share) {
    expected = Plane<V3f>(w, h);
    for (std::size_t i = 0; i < expected.size(); ++i) {
      if (holes[i]) continue;
      // Where the blend takes the nearer of two surfaces it is mostly right (the nearer
      // one hides the other), so the whole difference there would overstate the error:
      // taking it measured 1.71 % per segment against an outcome of 0.70 %, correlation
      // 0.09 over 8 segments (the atrium, 200 frames at 320x240); half way, 0.98 %,
      // 0.15.
      const BlendPick k = blend_pick(wa, wb, i, 1.0f - time, time, DepthTolerance{});
      const float wt = k.mixed ? k.weight_a : 0.5f;
      expected[i] = image_a[i] * wt + image_b[i] * (1.0f - wt);
    }
  }
  if (options.highlight) {
    compare_highlights(wa, wb, holes, key_a.camera, key_b.camera, camera_m, time,
                       options.highlight, DepthTolerance{}, options.threads, image_a,
                       image_b, options.expected_share ? &expected : nullptr);
  }
  if (options.antialias) {
    // Both warps antialiased as the derived frames will be, on m's planes (lent to m
    // for the while: the resolve reads no other), into the warps' normals, which
    // nothing reads after compare_highlights.
    Frame m;
    m.index = segment.middle();
    m.camera = camera_m;
    m.depth = std::move(depth);
    m.id = std::move(id);
    m.material = std::move(material);
    // All at once: they share m's geometry, so its rays are traced once.
    Plane<V3f> resolved_expected;
    const Plane<V3f>* in[] = {&image_a, &image_b, &expected};
    Plane<V3f>* out[] = {&wa.normal, &wb.normal, &resolved_expected};
    const std::size_t planes = options.expected_share ? 3 : 2;
    options.antialias(m, std::span(in, planes), holes, std::span(out, planes));
    std::swap(image_a, wa.normal);
    std::swap(image_b, wb.normal);
    if (options.expected_share) expected = std::move(resolved_expected);
    depth = std::move(m.depth);
    id = std::move(m.id);
    material = std::move(m.material);
  }
  // m's velocity: its points projected into m - 1 and m + 1 (in front and inside; no
  // occlusion test, those frames do not exist yet). The flow is freed before the metric.
  const Plane<V2f> velocity = image_velocity(
      frame_flow(camera_m, depth, camera_before, nullptr, camera_after, nullptr));
  r.warp_seconds = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  AqmResult aqm = metric.compare(image_a, image_b, velocity);
  r.aqm_seconds = seconds_since(t0);
  r.max_probability = aqm.max_probability;
  r.share_above_1jnd_unmasked = aqm.share_above_1jnd;

  Plane<std::uint8_t> ignore = dilate(holes, options.hole_margin);
  for (std::size_t i = 0; i < material.size() && !r.specular_analysis; ++i)
    r.specular_analysis =
        id[i] != 0 && is_view_dependent(static_cast<MaterialClass>(material[i]));
  if (r.specular_analysis) {
    r.retrace_objects = select_objects(aqm.probability, id, material, ignore, options);
    for (std::size_t i = 0; i < ignore.size(); ++i)
      if (std::binary_search(r.retrace_objects.begin(), r.retrace_objects.end(), id[i]))
        ignore[i] = 1;
  }
  r.share_above_1jnd = share_above(aqm.probability, 0.75, &ignore);
  r.split = segment.splittable() && (r.share_above_1jnd > options.split_share ||
                                     r.hole_share > options.split_hole_share);
  if (options.expected_share) {
    aqm = AqmResult{};  // the first comparison's planes, before the second's
    t0 = std::chrono::steady_clock::now();
    // Of all of m's pixels: holes and re-traced objects are traced, their error the
    // trace's own; the margin around the holes (masked from the metric, whose band
    // filters spread a hole's edge) is taken to be as the rest.
    std::size_t traced = 0;
    for (std::size_t i = 0; i < holes.size(); ++i)
      traced += holes[i] || std::binary_search(r.retrace_objects.begin(),
                                               r.retrace_objects.end(), id[i]);
    const auto masked = static_cast<double>(traced);
    r.expected_share_above_1jnd =
        share_above(metric.compare(expected, image_b, velocity).probability, 0.75,
                    &ignore) *
        (1.0 - masked / static_cast<double>(ignore.size()));
    r.aqm_seconds += seconds_since(t0);
  }
  metric.release_scratch();
  return r;
}

}  // namespace wt
