#pragma once
// The error of a mode's frames against the reference frames, for `walkthrough bench`:
// display-referred PSNR and the Animation Quality Metric at the frames' own velocities.
#include "engine/aqm/viewing_conditions.hpp"
#include "io/output_pattern.hpp"

#include <vector>

namespace wt {

struct ModeError {
  double psnr_db = 0;  // PSNR of the mean squared error over all frames (99: identical)
  double min_psnr_db = 0;            // the worst frame's
  double share_above_1jnd = 0;       // mean over the frames of the AQM's share_above_1jnd
  double max_share_above_1jnd = 0;   // its maximum over the frames
  int worst_frame = -1;              // where that maximum is
  std::vector<double> frame_shares;  // per frame of the range, in order
};

// Frames first..last of every test against the reference's (EXR, as `render` writes
// them); each frame's velocity comes from the reference frame's flow channels. One metric
// for all (threads: 1 or 2). Throws wt::Error naming a missing or mismatched file.
std::vector<ModeError> compare_to_reference(const OutputPattern& reference,
                                            const std::vector<OutputPattern>& tests,
                                            int first, int last,
                                            const ViewingConditions& viewing,
                                            int threads);

}  // namespace wt
