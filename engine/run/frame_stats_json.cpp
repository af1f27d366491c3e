#include "engine/run/frame_stats_json.hpp"

namespace wt {

nlohmann::json frame_stats_json(const Frame& frame, const FrameStats& st,
                                const OutputJob& job, double output_seconds) {
  const double px = static_cast<double>(st.pixels);
  auto analysis_json = [](const SegmentAnalysis& a) {
    nlohmann::json j{{"a", a.segment.a},
                     {"b", a.segment.b},
                     {"middle", a.segment.middle()},
                     {"split", a.split},
                     {"camera_at_rest", a.camera_at_rest},
                     {"specular_analysis", a.specular_analysis},
                     {"share_above_1jnd", a.share_above_1jnd},
                     {"share_above_1jnd_unmasked", a.share_above_1jnd_unmasked},
                     {"max_probability", a.max_probability},
                     {"hole_share", a.hole_share},
                     {"retrace_objects", a.retrace_objects}};
    if (a.expected_share_above_1jnd >= 0)
      j["expected_share_above_1jnd"] = a.expected_share_above_1jnd;
    return j;
  };
  nlohmann::json j = {
      {"frame", frame.index},
      {"kind", st.key ? "key" : "derived"},
      {"traced_share", static_cast<double>(st.traced) / px},
      {"traced_share_holes", static_cast<double>(st.holes) / px},
      {"traced_share_objects", static_cast<double>(st.objects) / px},
      {"traced_share_unseen", static_cast<double>(st.unseen) / px},
      {"traced_share_edges", static_cast<double>(st.edges) / px},
      {"traced_share_from_keyframes", static_cast<double>(st.from_keyframes) / px},
      {"traced_share_from_middle", static_cast<double>(st.from_middle) / px},
      {"middle_traced_share", static_cast<double>(st.middle_traced) / px},
      {"reused_keyframe", st.reused},
      {"primary_rays", st.primary_rays},
      {"seconds",
       {{"trace", st.trace_seconds},
        {"warp", st.warp_seconds},
        {"blend", st.blend_seconds},
        {"flow", job.flow_seconds},
        {"filter", job.filter_seconds},
        {"aqm", st.aqm_seconds},
        {"output", output_seconds}}}};
  if (job.filtered)
    j["antialiasing"] = {{"resolved_share", static_cast<double>(job.aa_pixels) / px},
                         {"shaded_samples", job.aa_shaded},
                         {"primary_rays", job.aa_rays}};
  if (!st.key && !st.reused)
    j["secondary_hits"] = {{"diffuse", st.secondary_hits},
                           {"from_keyframes", st.secondary_hits_from_keyframes},
                           {"from_reflections", st.secondary_hits_from_reflections},
                           {"from_middle", st.secondary_hits_from_middle}};
  if (st.segment) j["segment"] = analysis_json(*st.segment);
  if (!st.decisions.empty()) {
    j["decisions"] = nlohmann::json::array();
    for (const SegmentAnalysis& a : st.decisions)
      j["decisions"].push_back(analysis_json(a));
  }
  return j;
}

}  // namespace wt
