// Prints the AQM's cost per 640x480 pair and its calibration report: thresholds against
// 1/CSF at and between the Cortex bands' peaks, and against human detection data.
//   aqm_bench [--quick] [--orientations] [--runs N] [--data FILE.csv]
// --quick: timing only; --orientations: the grid of thresholds over orientations only.
// Run from the project root (the data lies in ../shared/data).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/aqm/cortex_transform.hpp"
#include "engine/aqm/gabor_threshold.hpp"
#include "engine/aqm/global_contrast.hpp"
#include "engine/aqm/human_thresholds.hpp"
#include "engine/aqm/spatio_velocity_csf.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/cli/tool_main.hpp"

namespace {

using namespace wt;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Deterministic value noise in [0, 1).
float hash01(std::uint32_t x, std::uint32_t y, std::uint32_t seed) {
  std::uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffffffu) / 16777216.0f;
}

// A frame with structure at all scales (smooth gradients, edges, texture) in linear RGB.
Plane<V3f> textured_frame(int w, int h) {
  Plane<V3f> p(w, h, V3f(0, 0, 0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float fx = static_cast<float>(x) / static_cast<float>(w),
                  fy = static_cast<float>(y) / static_cast<float>(h);
      const float tiles = ((x / 40 + y / 40) % 2) ? 0.15f : 0.0f;
      const float texture = 0.1f * hash01(static_cast<std::uint32_t>(x / 2),
                                          static_cast<std::uint32_t>(y / 2), 1);
      const float base = 0.2f + 0.4f * fx + 0.2f * std::sin(6.0f * fy) + tiles + texture;
      p(x, y) = V3f(base, 0.9f * base, 0.8f * base + 0.05f);
    }
  return p;
}

// The same frame with the errors a warped in-between frame shows: fine noise over one
// region and a shifted band of texture.
Plane<V3f> degraded_frame(const Plane<V3f>& ref) {
  Plane<V3f> p = ref;
  for (int y = 0; y < p.height(); ++y)
    for (int x = 0; x < p.width(); ++x) {
      if (x > p.width() / 3 && x < 2 * p.width() / 3)
        p(x, y) += V3f(0.04f * (hash01(static_cast<std::uint32_t>(x),
                                       static_cast<std::uint32_t>(y), 7) -
                                0.5f));
      if (y > p.height() / 2 && y < p.height() / 2 + 40 && x + 2 < p.width())
        p(x, y) = ref(x + 2, y);
    }
  return p;
}

// A camera's forward motion: flow grows from the centre outwards, up to ~8 px/frame.
Plane<V2f> zoom_flow(int w, int h) {
  Plane<V2f> v(w, h, V2f(0, 0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      v(x, y) = V2f(0.025f * static_cast<float>(x - w / 2),
                    0.025f * static_cast<float>(y - h / 2));
  return v;
}

void timing(int runs, int w, int h, bool all_cases) {
  const Plane<V3f> ref = textured_frame(w, h);
  const Plane<V3f> test = degraded_frame(ref);
  const Plane<V2f> flow = zoom_flow(w, h);
  std::printf("== cost per %dx%d pair (median of %d runs after one warm-up)\n", w, h,
              runs);
  auto mib = [](int width, int height) {
    return static_cast<double>(AnimationQualityMetric::working_set_bytes(width, height)) /
           (1024.0 * 1024.0);
  };
  std::printf("working set: %.1f MiB at %dx%d\n", mib(w, h), w, h);
  struct Case {
    const char* name;
    Tracking tracking;
    int threads;
  };
  for (const Case c : {Case{"pursuit, 2 threads", Tracking::Pursuit, 2},
                       Case{"pursuit, 1 thread", Tracking::Pursuit, 1},
                       Case{"conservative, 2 threads", Tracking::Conservative, 2}}) {
    if (!all_cases && c.threads != 2) continue;
    ViewingConditions v;
    v.tracking = c.tracking;
    const auto t0 = Clock::now();
    AnimationQualityMetric metric(w, h, v, c.threads);
    const double setup = ms_since(t0);
    AqmResult r = metric.compare(ref, test, flow);
    std::vector<double> times, cpu;
    for (int i = 0; i < runs; ++i) {
      const auto t1 = Clock::now();
      const std::clock_t c1 = std::clock();
      r = metric.compare(ref, test, flow);
      cpu.push_back(1000.0 * static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC);
      times.push_back(ms_since(t1));
    }
    // CPU time too: on a machine shared with other work the wall time alone misleads.
    std::printf(
        "%-24s %7.1f ms per pair, %6.1f ms CPU (setup %.0f ms once; share above 1 JND "
        "%.3f)\n",
        c.name, median(times), median(cpu), setup, r.share_above_1jnd);
  }
  std::printf("goal: <= %s per pair\n\n",
              w * h > 640 * 480 ? "1.2 s (1080p)" : "150 ms (640x480)");
}

GaborStimulus stimulus(double f, double v, double orientation_deg = 0) {
  GaborStimulus s;
  s.frequency_cpd = f;
  s.orientation_deg = orientation_deg;
  s.sigma_deg = std::max(1.0, 2.0 / f);  // at least two periods per sigma
  s.velocity_deg_s = v;
  return s;
}

// Threshold of the metric minus 1/CSF, log10; NaN where 1/CSF is not displayable.
double threshold_error(double f, double v, const ViewingConditions& viewing,
                       double orientation_deg = 0) {
  const double csf = csf_for_image_velocity(f, v, viewing.tracking);
  if (1.0 / csf > 0.5) return std::nan("");
  const ThresholdMeasurement m =
      detection_threshold(stimulus(f, v, orientation_deg), viewing);
  if (!m.detectable) return std::nan("");
  return std::log10(m.contrast * csf);
}

void calibration() {
  ViewingConditions viewing;
  const double csf = csf_for_image_velocity(5.0, 0.0, viewing.tracking);
  const ThresholdMeasurement m = detection_threshold(stimulus(5.0, 0.0), viewing);
  std::printf(
      "== calibration (30 ppd, 50 cd/m^2 background, Gabor sigma = max(1, 2/f) deg)\n");
  std::printf(
      "stimulus: static 5 cpd Gabor, sigma 1 deg; stored gain %.4f; the gain that puts "
      "it exactly at\n"
      "P = 0.75 for contrast 1/CSF is %.4f (threshold error now %+.4f log10)\n\n",
      kCalibrationGain, kCalibrationGain * m.contrast * csf,
      std::log10(m.contrast * csf));

  const std::vector<double> velocities{0, 1, 2, 4, 8};
  auto table = [&](const char* title, const std::vector<double>& freqs,
                   Tracking tracking) {
    ViewingConditions v;
    v.tracking = tracking;
    std::printf(
        "%s, tracking %s: log10(threshold x CSF), '-' where 1/CSF > 0.5\n  cpd \\ deg/s",
        title, to_string(tracking));
    for (double vel : velocities) std::printf("%8.0f", vel);
    std::printf("\n");
    double worst = 0;
    for (double f : freqs) {
      std::printf("  %6.2f     ", f);
      for (double vel : velocities) {
        const double e = threshold_error(f, vel, v);
        if (std::isnan(e)) {
          std::printf("%8s", "-");
        } else {
          std::printf("%+8.3f", e);
          worst = std::max(worst, std::abs(e));
        }
      }
      std::printf("\n");
    }
    std::printf("  largest |error| %.3f log10\n", worst);
  };
  const std::vector<double> peaks{1.25, 2.5, 5.0, 10.0};
  const std::vector<double> between{1.25 * std::sqrt(2.0), 2.5 * std::sqrt(2.0),
                                    5.0 * std::sqrt(2.0), 10.0 * std::sqrt(2.0)};
  table("band peaks (goal |error| <= 0.15)", peaks, Tracking::Pursuit);
  table("band peaks (goal |error| <= 0.15)", peaks, Tracking::None);
  table("between bands (geometric midpoints)", between, Tracking::Pursuit);
  table("between bands (geometric midpoints)", between, Tracking::None);
  std::printf(
      "band 1 peaks at %.3f c/p = %.0f cpd, beyond the 0.5 c/p Nyquist limit: not "
      "measurable.\n",
      band_peak_cycles_per_pixel(1), band_peak_cycles_per_pixel(1) * viewing.ppd);
  std::printf(
      "Above ~0.25 contrast the non-linearity's distortion product (a lower mean "
      "response under the\n"
      "Gabor) reaches the base band first and caps the threshold (README.md).\n\n");
}

// Every orientation 0..90 deg in 15 deg steps at the band peaks and between them, each
// at every velocity: the worst |error| over the velocities, and the error at rest.
void orientation_grid() {
  const std::vector<double> velocities{0, 1, 2, 4, 8};
  const std::vector<double> orientations{0, 15, 30, 45, 60, 75, 90};
  std::vector<double> freqs;
  for (double f : {1.25, 2.5, 5.0, 10.0}) {
    freqs.push_back(f);
    freqs.push_back(f * std::sqrt(2.0));
  }
  for (Tracking tracking : {Tracking::Pursuit, Tracking::None}) {
    ViewingConditions v;
    v.tracking = tracking;
    std::printf(
        "== orientations, tracking %s: log10(threshold x CSF) at rest / largest |error| "
        "over 0..8 deg/s\n  cpd   \\ deg",
        to_string(tracking));
    for (double o : orientations) std::printf("%13.0f", o);
    std::printf("\n");
    double worst_peak = 0, worst_between = 0;
    for (std::size_t i = 0; i < freqs.size(); ++i) {
      const bool peak = i % 2 == 0;
      std::printf("  %5.2f %s", freqs[i], peak ? "peak" : "mid ");
      for (double o : orientations) {
        const double rest = threshold_error(freqs[i], 0, v, o);
        double worst = std::isnan(rest) ? 0 : std::abs(rest);
        for (double vel : velocities) {
          if (vel == 0) continue;
          const double e = threshold_error(freqs[i], vel, v, o);
          if (!std::isnan(e)) worst = std::max(worst, std::abs(e));
        }
        std::printf("  %+6.3f/%.3f", rest, worst);
        (peak ? worst_peak : worst_between) =
            std::max(peak ? worst_peak : worst_between, worst);
      }
      std::printf("\n");
    }
    std::printf(
        "  largest |error|: band peaks %.3f (goal <= 0.15), between bands %.3f\n\n",
        worst_peak, worst_between);
  }
}

void human_data(const std::string& path) {
  std::vector<HumanThreshold> rows;
  try {
    rows = read_human_thresholds(path);
  } catch (const std::exception& e) {
    std::printf("== human data: skipped (%s)\n", e.what());
    return;
  }
  std::printf(
      "== human data: %s, %zu thresholds; observers fixate, so tracking none;\n"
      "   published constants, no fitting; error = log10(model threshold / human "
      "threshold)\n",
      path.c_str(), rows.size());
  struct Sum {
    double squares = 0, total = 0;
    int n = 0;
    void add(double e) { squares += e * e, total += e, ++n; }
    double rms() const { return n ? std::sqrt(squares / n) : std::nan(""); }
    double bias() const { return n ? total / n : std::nan(""); }
  };
  // Where walkthroughs live: up to 12 cpd and 10 Hz (slow camera motion at 30 ppd).
  auto working_range = [](const HumanThreshold& r) {
    return r.frequency_cpd <= 12 && r.temporal_hz <= 10;
  };
  // (a) The model's CSF at the stimulus' own frequency and speed.
  std::map<std::string, Sum> closed;
  Sum closed_all, closed_range;
  for (const HumanThreshold& r : rows) {
    const double model =
        1.0 / csf_for_image_velocity(r.frequency_cpd, r.velocity_deg_s(), Tracking::None);
    const double e = std::log10(model * r.sensitivity);
    closed[r.dataset].add(e);
    closed_all.add(e);
    if (working_range(r)) closed_range.add(e);
  }
  std::printf("(a) 1/CSF(rho, max(v, 0.15)): RMS log10 error %.3f over %d (mean %+.3f)",
              closed_all.rms(), closed_all.n, closed_all.bias());
  for (const auto& [name, s] : closed)
    std::printf("; %s %.3f (%d)", name.c_str(), s.rms(), s.n);
  std::printf("\n    up to 12 cpd and 10 Hz: %.3f over %d (mean %+.3f)\n",
              closed_range.rms(), closed_range.n, closed_range.bias());
  // (b) The whole metric on the stimulus (Gabor of the row's sigma, background at the
  // row's luminance), at 60 ppd so that up to ~25 cpd lies below Nyquist.
  ViewingConditions v;
  v.ppd = 60;
  v.tracking = Tracking::None;
  std::map<std::string, Sum> full;
  Sum full_all, full_range;
  int skipped = 0;
  const auto t0 = Clock::now();
  for (const HumanThreshold& r : rows) {
    GaborStimulus s;
    s.frequency_cpd = r.frequency_cpd;
    s.sigma_deg = r.sigma_deg;
    s.velocity_deg_s = r.velocity_deg_s();
    s.background = r.luminance / v.peak_luminance;
    if (r.frequency_cpd > 0.85 * 0.5 * v.ppd || gabor_image_size(s, v.ppd) > 512) {
      ++skipped;
      continue;
    }
    const ThresholdMeasurement m = detection_threshold(s, v);
    if (!m.detectable) {
      ++skipped;
      continue;
    }
    const double e = std::log10(m.contrast * r.sensitivity);
    full[r.dataset].add(e);
    full_all.add(e);
    if (working_range(r)) full_range.add(e);
  }
  std::printf("(b) the full metric, 60 ppd: RMS log10 error %.3f over %d (mean %+.3f)",
              full_all.rms(), full_all.n, full_all.bias());
  for (const auto& [name, s] : full)
    std::printf("; %s %.3f (%d)", name.c_str(), s.rms(), s.n);
  std::printf("\n    up to 12 cpd and 10 Hz: %.3f over %d (mean %+.3f)", full_range.rms(),
              full_range.n, full_range.bias());
  std::printf(
      "\n    (%d skipped: above 0.85 Nyquist, larger than 512 px or not detectable; %.0f "
      "s)\n",
      skipped, ms_since(t0) / 1000.0);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, orientations_only = false;
  int runs = 9;
  std::string data = "../shared/data/csf-thresholds.csv";
  CLI::App app{"The AQM's cost per pair and its calibration report", "aqm_bench"};
  app.add_flag("--quick", quick, "timing only");
  app.add_flag("--orientations", orientations_only,
               "the grid of thresholds over orientations only");
  wt::add_runs_option(app, runs);
  app.add_option("--data", data, "human detection thresholds (CSV)")
      ->capture_default_str();
  return wt::run_tool(app, argc, argv, [&]() -> int {
    std::printf("viewing conditions (defaults): %s\n\n",
                describe(ViewingConditions{}).c_str());
    if (orientations_only) {
      orientation_grid();
      return 0;
    }
    timing(runs, 640, 480, true);
    timing(std::max(1, runs / 3), 1920, 1080, false);
    if (quick) return 0;
    calibration();
    orientation_grid();
    human_data(data);
    return 0;
  });
}
