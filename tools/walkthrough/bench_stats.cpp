#include "tools/walkthrough/bench_stats.hpp"

#include "engine/util/error.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <utility>
#include <vector>

namespace wt {

namespace {

// A stage the stats do not list (a mode that has no such stage) counts 0 s.
double seconds_of(const nlohmann::json& seconds, const char* stage) {
  const auto it = seconds.find(stage);
  return it != seconds.end() && it->is_number() ? it->get<double>() : 0.0;
}

}  // namespace

StageFigures read_stage_figures(const std::string& path, int expected_frames) {
  std::ifstream in(path);
  if (!in) throw Error("'" + path + "': cannot open the stats");
  StageFigures f;
  double key_trace = 0, derived_trace = 0;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::string where = "'" + path + "' line " + std::to_string(number);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw Error(where + ": not JSON (" + e.what() + ")");
    }
    if (!j.is_object() || !j.contains("frame") || !j.contains("kind") ||
        !j.contains("traced_share") || !j.contains("seconds") ||
        !j["traced_share"].is_number() || !j["seconds"].is_object() ||
        !j["kind"].is_string())
      throw Error(where +
                  ": expected an object with frame, kind, traced_share and seconds");
    const nlohmann::json& s = j["seconds"];
    const bool key = j["kind"].get<std::string>() == "key";
    ++f.frames;
    f.keyframes += key ? 1 : 0;
    f.traced_share += j["traced_share"].get<double>();
    const double trace = seconds_of(s, "trace"), warp = seconds_of(s, "warp"),
                 blend = seconds_of(s, "blend"), filter = seconds_of(s, "filter"),
                 aqm = seconds_of(s, "aqm"), output = seconds_of(s, "output");
    f.trace += trace, f.warp += warp, f.blend += blend, f.filter += filter, f.aqm += aqm,
        f.output += output;
    (key ? key_trace : derived_trace) += trace;
  }
  if (f.frames == 0 || f.frames != expected_frames)
    throw Error("'" + path + "': " + std::to_string(f.frames) + " frames, expected " +
                std::to_string(expected_frames));
  const double n = static_cast<double>(f.frames);
  f.traced_share /= n;
  f.trace /= n, f.warp /= n, f.blend /= n, f.filter /= n, f.aqm /= n, f.output /= n;
  f.trace_per_keyframe = f.keyframes ? key_trace / f.keyframes : 0;
  f.trace_per_derived =
      f.frames > f.keyframes ? derived_trace / (f.frames - f.keyframes) : 0;
  return f;
}

PlannerAgreement planner_agreement(const std::string& path, int first,
                                   const std::vector<double>& shares,
                                   const std::vector<double>* trace_shares) {
  const bool traced = trace_shares && trace_shares->size() == shares.size();
  std::ifstream in(path);
  if (!in) throw Error("'" + path + "': cannot open the stats");
  PlannerAgreement r;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("segment") || !j.contains("frame")) continue;
    const nlohmann::json& seg = j["segment"];
    const int frame = j["frame"].get<int>(), a = seg.value("a", 0), b = seg.value("b", 0);
    const auto k = static_cast<std::size_t>(frame - first);
    if (frame < first || k >= shares.size()) continue;
    if (r.segments.empty() || r.segments.back().a != a || r.segments.back().b != b)
      r.segments.push_back({a, b, 0, seg.value("share_above_1jnd", 0.0), 0.0,
                            seg.value("expected_share_above_1jnd", -1.0),
                            traced ? 0.0 : -1.0});
    SegmentOutcome& s = r.segments.back();
    s.actual += shares[k];
    if (traced) s.trace += (*trace_shares)[k];
    ++s.frames;
  }
  for (SegmentOutcome& s : r.segments) {
    s.actual /= s.frames;
    if (traced) s.trace /= s.frames;
  }
  // Pearson's correlation of a figure of the segments with their outcome, over those
  // that have it (0 with fewer than 3).
  auto correlation = [&](auto figure, auto outcome) {
    std::vector<std::pair<double, double>> xy;
    for (const SegmentOutcome& s : r.segments)
      if (figure(s) >= 0) xy.emplace_back(figure(s), outcome(s));
    if (xy.size() < 3) return 0.0;
    const double n = static_cast<double>(xy.size());
    double mx = 0, my = 0;
    for (const auto& [x, y] : xy) mx += x / n, my += y / n;
    double sxy = 0, sxx = 0, syy = 0;
    for (const auto& [x, y] : xy) {
      sxy += (x - mx) * (y - my);
      sxx += (x - mx) * (x - mx);
      syy += (y - my) * (y - my);
    }
    return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
  };
  const auto actual = [](const SegmentOutcome& s) { return s.actual; };
  r.correlation =
      correlation([](const SegmentOutcome& s) { return s.predicted; }, actual);
  r.expected_correlation =
      correlation([](const SegmentOutcome& s) { return s.expected; }, actual);
  if (traced)
    r.added_correlation = correlation([](const SegmentOutcome& s) { return s.expected; },
                                      [](const SegmentOutcome& s) { return s.added(); });
  return r;
}

}  // namespace wt
