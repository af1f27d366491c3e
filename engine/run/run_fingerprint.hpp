#pragma once
// What made a frame: every option that changes its pixels (scene and path by content,
// mode, size, the planner's thresholds, the metric's viewing conditions, antialiasing,
// the file encoding) and the program's version, as text lines "key=value" and a 64-bit
// hash of them. Stored in every frame (EXR header, PNG text chunk) and in the stats, so
// that --resume keeps only the frames of the same run and a reader can tell what made a
// file. Not part of it: the range, the thread count, the memory budget and the outputs,
// which do not change a frame's pixels.
#include <map>
#include <string>
#include <vector>

namespace wt {

struct RunOptions;

struct RunFingerprint {
  std::string text;  // "key=value" lines, in a fixed order
  std::string hash;  // 16 hex digits of the text's hash
};

// fps: the playback rate the run uses (the path's unless --fps says otherwise).
// Throws wt::Error naming the scene or path file when it cannot be read.
RunFingerprint run_fingerprint(const RunOptions& options, double fps);

// The keys of a frame's metadata (EXR string attributes, PNG tEXt chunks): the run's
// fingerprint hash and text, and the frame's own kind ("key" or "derived") and share of
// pixels ray traced, which `walkthrough sheet` shows.
inline constexpr const char* kFingerprintKey = "walkthrough:fingerprint";
inline constexpr const char* kRunKey = "walkthrough:run";
inline constexpr const char* kKindKey = "walkthrough:kind";
inline constexpr const char* kTracedKey = "walkthrough:traced";

// The "key=value" lines of a fingerprint's text.
std::map<std::string, std::string> fingerprint_fields(const std::string& text);

// The keys whose values differ between two fingerprint texts, as "key: a -> b", in
// the text's order (for the message that says why a frame is re-rendered).
std::vector<std::string> fingerprint_differences(const std::string& from,
                                                 const std::string& to);

// "0.1 (git 1a2b3c4d5e6f)": the project's version and the commit the build was
// configured at.
const char* program_version();

}  // namespace wt
