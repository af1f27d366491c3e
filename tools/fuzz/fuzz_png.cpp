// libFuzzer target: the png reader (see fuzz_targets.hpp).
#include "tools/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  wt::fuzz::png(data, size);
  return 0;
}
