#pragma once
// The frames a run writes, as render managers and Blender's users write them: single
// frames, ranges and ranges with a step, separated by commas ("0-99", "0-100x2",
// "1,5,9-12"). Every frame is rendered as it is in a run over the whole walkthrough (the
// stream renders the neighbours it needs and plans each segment the same way), so a
// selection's frames equal the whole run's.
#include <functional>
#include <string>
#include <vector>

namespace wt {

struct FrameSpan {
  int first = 0, last = 0;  // 0-based, inclusive
  int step = 1;             // first, first + step, ... up to last
};

class FrameSelection {
 public:
  FrameSelection() = default;  // every frame of the walkthrough
  static FrameSelection range(int first, int last);
  // "A", "A-B", "A-BxS" (or "A-B:S"), separated by commas; spaces allowed. Throws
  // wt::UsageError naming --frames for anything else, B < A, or a step below 1.
  static FrameSelection parse(const std::string& text);

  bool all() const { return spans_.empty(); }
  const std::vector<FrameSpan>& spans() const { return spans_; }
  // Throws wt::Error when a frame is past the walkthrough's last (frame_count - 1).
  void check(int frame_count) const;
  bool contains(int frame) const;
  // The first and last frame selected of a walkthrough of frame_count frames (checked).
  int first_frame(int frame_count) const;
  int last_frame(int frame_count) const;
  // The frames, increasing and without repeats (checked). A long walkthrough's frames are
  // better walked with contains() between first_frame() and last_frame(): this holds
  // them all.
  std::vector<int> frames(int frame_count) const;
  // As the user would write it: "0-100x2,7"; "all" for the whole walkthrough.
  std::string text() const;

 private:
  std::vector<FrameSpan> spans_;
};

// A run of consecutive frames the stream renders, and the frames of it that it writes
// (those between emit_first and emit_last that the run still has to write).
struct RenderStretch {
  int render_first = 0, render_last = 0;
  int emit_first = 0, emit_last = 0;
};

// The stretches that give the frames to write with `halo` rendered neighbours on each
// side inside 0..frame_count-1: stretches that overlap or touch are one, so no frame is
// rendered twice. writes(i) says whether frame i of first..last is to be written. Each
// stretch is handed to `run` as soon as it is whole, so nothing but the current one is
// held (a walkthrough of any length); `run` returns false to stop.
void for_each_stretch(int first, int last, const std::function<bool(int)>& writes,
                      int halo, int frame_count,
                      const std::function<bool(const RenderStretch&)>& run);
// The stretches of a list of frames (increasing), all at once.
std::vector<RenderStretch> render_stretches(const std::vector<int>& to_write, int halo,
                                            int frame_count);

// A compact text of a sorted list of frames: consecutive ones as "A-B", e.g. "0-4,9".
std::string frames_text(const std::vector<int>& frames);

}  // namespace wt
