#pragma once
// Output file names from a pattern: "frames/%04d.exr" or "frames/####.png". The extension
// picks the format.
#include <string>

namespace wt {

enum class ImageFormat { Exr, Png };

class OutputPattern {
 public:
  // The frame number (%0Nd, %d or a run of #) is in the file name, once; the folders may
  // hold % and # as they are. Throws wt::UsageError when the file name has no frame
  // number or more than one, or an extension other than .exr / .png.
  explicit OutputPattern(std::string pattern);
  std::string path(int frame) const;
  ImageFormat format() const { return format_; }
  const std::string& pattern() const { return pattern_; }

 private:
  std::string pattern_, prefix_, suffix_;
  int digits_ = 0;
  ImageFormat format_ = ImageFormat::Exr;
};

}  // namespace wt
