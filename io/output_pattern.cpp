#include "io/output_pattern.hpp"

#include "engine/util/error.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <regex>

namespace wt {

OutputPattern::OutputPattern(std::string pattern) : pattern_(std::move(pattern)) {
  const std::string where = "--out '" + pattern_ + "'";
  static const std::regex printf_field(R"(%(0?)(\d*)d)");
  static const std::regex hash_field(R"(#+)");
  // The frame number is in the file name: a folder may be called 'take#2' or '100%'.
  const std::size_t slash = pattern_.find_last_of('/');
  const std::string folder =
      slash == std::string::npos ? std::string() : pattern_.substr(0, slash + 1);
  const std::string name = pattern_.substr(folder.size());
  std::smatch m;
  const auto printf_count =
      std::distance(std::sregex_iterator(name.begin(), name.end(), printf_field),
                    std::sregex_iterator());
  const auto hash_count = std::distance(
      std::sregex_iterator(name.begin(), name.end(), hash_field), std::sregex_iterator());
  if (printf_count + hash_count == 0)
    throw UsageError(where +
                     ": the file name needs a frame number, e.g. %04d or #### "
                     "(out/%04d.png)");
  if (printf_count + hash_count > 1)
    throw UsageError(where + ": the file name has more than one frame number");
  if (printf_count == 1) {
    std::regex_search(name, m, printf_field);
    digits_ = m[2].length() ? std::stoi(m[2].str()) : 0;
    if (digits_ > 12) throw UsageError(where + ": at most 12 digits");
  } else {
    std::regex_search(name, m, hash_field);
    digits_ = static_cast<int>(m.length(0));
  }
  prefix_ = folder + m.prefix().str();
  suffix_ = m.suffix().str();
  if (m.prefix().str().find('%') != std::string::npos ||
      suffix_.find('%') != std::string::npos)
    throw UsageError(where + ": only one %d field is allowed in the file name");
  std::string ext = suffix_.substr(std::min(
      suffix_.size(),
      suffix_.rfind('.') == std::string::npos ? suffix_.size() : suffix_.rfind('.')));
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".exr")
    format_ = ImageFormat::Exr;
  else if (ext == ".png")
    format_ = ImageFormat::Png;
  else
    throw UsageError(where + ": the extension must be .exr or .png");
}

std::string OutputPattern::path(int frame) const {
  char number[32];
  std::snprintf(number, sizeof(number), "%0*d", digits_, frame);
  return prefix_ + number + suffix_;
}

}  // namespace wt
