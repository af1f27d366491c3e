#include "engine/run/frame_selection.hpp"

#include "engine/util/error.hpp"

#include <algorithm>
#include <regex>

namespace wt {

FrameSelection FrameSelection::range(int first, int last) {
  FrameSelection s;
  s.spans_.push_back({first, last, 1});
  return s;
}

FrameSelection FrameSelection::parse(const std::string& text) {
  static const std::regex item(R"(\s*(\d+)\s*(?:-\s*(\d+)\s*(?:[x:]\s*(\d+)\s*)?)?)");
  const std::string what = "--frames '" + text + "'";
  const auto number = [&](const std::string& digits) {
    if (digits.size() > 9) throw UsageError(what + ": number too large");
    return std::stoi(digits);
  };
  FrameSelection s;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(
        start, comma == std::string::npos ? std::string::npos : comma - start);
    std::smatch m;
    if (!std::regex_match(part, m, item))
      throw UsageError(what +
                       ": expected frames as A, A-B or A-BxSTEP separated by "
                       "commas, 0-based and inclusive, e.g. 0-99 or 0-100x2,150");
    FrameSpan span;
    span.first = number(m[1].str());
    span.last = m[2].matched ? number(m[2].str()) : span.first;
    span.step = m[3].matched ? number(m[3].str()) : 1;
    if (span.last < span.first)
      throw UsageError(what + ": the range " + part + " is out of order (B < A)");
    if (span.step < 1) throw UsageError(what + ": the step must be at least 1");
    s.spans_.push_back(span);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return s;
}

void FrameSelection::check(int frame_count) const {
  for (const FrameSpan& s : spans_)
    if (s.last >= frame_count)
      throw Error("--frames '" + text() + "': the walkthrough has frames 0-" +
                  std::to_string(frame_count - 1));
  if (frame_count < 1) throw Error("the walkthrough has no frames");
}

bool FrameSelection::contains(int frame) const {
  if (all()) return frame >= 0;
  for (const FrameSpan& s : spans_)
    if (frame >= s.first && frame <= s.last && (frame - s.first) % s.step == 0)
      return true;
  return false;
}

int FrameSelection::first_frame(int frame_count) const {
  check(frame_count);
  if (all()) return 0;
  int first = spans_.front().first;
  for (const FrameSpan& s : spans_) first = std::min(first, s.first);
  return first;
}

int FrameSelection::last_frame(int frame_count) const {
  check(frame_count);
  if (all()) return frame_count - 1;
  int last = 0;
  for (const FrameSpan& s : spans_)
    last = std::max(last, s.first + (s.last - s.first) / s.step * s.step);
  return last;
}

std::vector<int> FrameSelection::frames(int frame_count) const {
  check(frame_count);
  std::vector<int> out;
  if (all()) {
    for (int i = 0; i < frame_count; ++i) out.push_back(i);
    return out;
  }
  for (const FrameSpan& s : spans_)
    for (int i = s.first; i <= s.last; i += s.step) out.push_back(i);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string FrameSelection::text() const {
  if (all()) return "all";
  std::string out;
  for (const FrameSpan& s : spans_) {
    if (!out.empty()) out += ',';
    out += std::to_string(s.first);
    if (s.last != s.first) out += "-" + std::to_string(s.last);
    if (s.step != 1) out += "x" + std::to_string(s.step);
  }
  return out;
}

void for_each_stretch(int first, int last, const std::function<bool(int)>& writes,
                      int halo, int frame_count,
                      const std::function<bool(const RenderStretch&)>& run) {
  bool open = false;
  RenderStretch current;
  for (int f = first; f <= last; ++f) {
    if (!writes(f)) continue;
    const RenderStretch s{std::max(0, f - halo), std::min(frame_count - 1, f + halo), f,
                          f};
    if (open && s.render_first <= current.render_last + 1) {
      current.render_last = s.render_last;
      current.emit_last = f;
      continue;
    }
    if (open && !run(current)) return;
    current = s;
    open = true;
  }
  if (open) run(current);
}

std::vector<RenderStretch> render_stretches(const std::vector<int>& to_write, int halo,
                                            int frame_count) {
  if (to_write.empty()) return {};
  std::vector<bool> listed(
      static_cast<std::size_t>(to_write.back() - to_write.front() + 1));
  for (const int f : to_write)
    listed[static_cast<std::size_t>(f - to_write.front())] = true;
  std::vector<RenderStretch> out;
  for_each_stretch(
      to_write.front(), to_write.back(),
      [&](int f) { return listed[static_cast<std::size_t>(f - to_write.front())]; }, halo,
      frame_count,
      [&](const RenderStretch& r) {
        out.push_back(r);
        return true;
      });
  return out;
}

std::string frames_text(const std::vector<int>& frames) {
  std::string out;
  for (std::size_t i = 0; i < frames.size();) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(frames[i]);
    if (j > i) out += "-" + std::to_string(frames[j]);
    i = j + 1;
  }
  return out;
}

}  // namespace wt
