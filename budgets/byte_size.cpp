#include "budgets/byte_size.hpp"

#include "engine/util/error.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>

namespace wt {

std::int64_t parse_byte_size(const std::string& text, const std::string& what) {
  const auto refuse = [&] {
    return UsageError(what + " '" + text +
                      "': expected a size in bytes such as 256M, 1.5G or 800K");
  };
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw refuse();
  }
  std::string unit = text.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1;
  if (!unit.empty() &&
      (unit[0] == 'K' || unit[0] == 'M' || unit[0] == 'G' || unit[0] == 'T')) {
    scale = unit[0] == 'K'   ? 0x1p10
            : unit[0] == 'M' ? 0x1p20
            : unit[0] == 'G' ? 0x1p30
                             : 0x1p40;
    unit.erase(0, 1);
  }
  if (!(unit.empty() || unit == "B" || unit == "IB")) throw refuse();
  const double bytes = value * scale;
  if (!std::isfinite(bytes) || bytes < 1 || bytes > 0x1p62) throw refuse();
  return static_cast<std::int64_t>(std::ceil(bytes));
}

std::string format_bytes(std::int64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / 0x1p20);
  return text;
}

}  // namespace wt
