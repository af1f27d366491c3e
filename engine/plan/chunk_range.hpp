#pragma once
// --chunk i/N: the i-th of N frame ranges of a walkthrough, for render farms. A chunk is
// a run of whole initial segments of the keyframe spacing rule, so that its frames are
// those of a run over the whole walkthrough (the hybrid plans each initial segment on its
// own). Keyframe a of segment [a, b] belongs to that segment's chunk, the last frame to
// the last chunk. With S segments, chunk i holds segments floor((i-1)S/N) to floor(iS/N)
// - 1: the chunks differ by at most one segment and cover every frame exactly once.
#include "engine/plan/key_spacing.hpp"

#include <string>

namespace wt {

struct ChunkIndex {
  int index = 1;  // 1-based
  int count = 1;
};

struct ChunkRange {
  int first = 0, last = 0;  // frames, 0-based and inclusive
};

// "i/N" with 1 <= i <= N; throws wt::UsageError naming --chunk otherwise.
ChunkIndex parse_chunk(const std::string& text);

// The initial segments of the spacing (a one-frame walkthrough has one, [0, 0]).
int segment_count(const KeySpacing& spacing);

// Throws wt::Error when i or N is out of range or N exceeds the number of segments.
ChunkRange chunk_range(const KeySpacing& spacing, ChunkIndex chunk);

}  // namespace wt
