#pragma once
// Byte counts as people write them: "256M", "1.5G", "800K", "1048576" (binary units:
// K = 2^10, M = 2^20, G = 2^30; an optional trailing "B" or "iB").
#include <cstdint>
#include <string>

namespace wt {

// Throws wt::Error naming `what` (the option) for anything else, zero or negative
// included.
std::int64_t parse_byte_size(const std::string& text, const std::string& what);
// "12.3 MiB" (one decimal), the way the budget is reported.
std::string format_bytes(std::int64_t bytes);

}  // namespace wt
