#pragma once
// The per-frame statistics line of `render --stats` (INTERFACE.md, JSON): the frame's
// kind, its traced share with its parts, the decisions of the segment analyses and every
// stage's seconds.
#include "engine/stream/frame_stream.hpp"

#include <nlohmann/json.hpp>

namespace wt {

nlohmann::json frame_stats_json(const Frame& frame, const FrameStats& stats,
                                const OutputJob& job, double output_seconds);

}  // namespace wt
