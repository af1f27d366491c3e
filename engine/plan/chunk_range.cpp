#include "engine/plan/chunk_range.hpp"

#include "engine/util/error.hpp"

#include <regex>

namespace wt {

namespace {
std::string chunk_text(ChunkIndex c) {
  return "--chunk " + std::to_string(c.index) + "/" + std::to_string(c.count);
}
}  // namespace

ChunkIndex parse_chunk(const std::string& text) {
  static const std::regex re(R"(\s*(\d{1,9})\s*/\s*(\d{1,9})\s*)");
  std::smatch m;
  const std::string what = "--chunk '" + text + "'";
  // Wrong by itself (malformed, or i outside 1..N): a usage error, exit status 2.
  if (!std::regex_match(text, m, re))
    throw UsageError(what + ": expected i/N, 1-based, e.g. 2/3");
  const ChunkIndex c{std::stoi(m[1].str()), std::stoi(m[2].str())};
  if (c.count < 1) throw UsageError(what + ": N must be at least 1");
  if (c.index < 1 || c.index > c.count)
    throw UsageError(what + ": i must be between 1 and N (1-based)");
  return c;
}

int segment_count(const KeySpacing& spacing) {
  const int keys = static_cast<int>(spacing.keyframes().size());
  return keys > 1 ? keys - 1 : 1;
}

ChunkRange chunk_range(const KeySpacing& spacing, ChunkIndex chunk) {
  if (chunk.count < 1) throw Error(chunk_text(chunk) + ": N must be at least 1");
  if (chunk.index < 1 || chunk.index > chunk.count)
    throw Error(chunk_text(chunk) + ": i must be between 1 and N (1-based)");
  const int segments = segment_count(spacing);
  if (chunk.count > segments)
    throw Error(chunk_text(chunk) + ": the walkthrough has " +
                std::to_string(spacing.frame_count()) + " frames in " +
                std::to_string(segments) + " segments of --key-every " +
                std::to_string(spacing.spacing()) + ", so at most " +
                std::to_string(segments) + " chunks");
  const std::vector<int> keys = spacing.keyframes();
  const int last = spacing.frame_count() - 1;
  // 64-bit products: S and N are each below 2^31.
  auto boundary = [&](int i) {
    return static_cast<int>(static_cast<long long>(i) * segments / chunk.count);
  };
  const int lo = boundary(chunk.index - 1), hi = boundary(chunk.index);
  const int first = keys[static_cast<std::size_t>(lo)];
  // A chunk ends before the keyframe that starts the next one; the last takes the last
  // frame.
  const int end =
      chunk.index == chunk.count ? last : keys[static_cast<std::size_t>(hi)] - 1;
  return {first, end};
}

}  // namespace wt
