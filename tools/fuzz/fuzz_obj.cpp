// libFuzzer target: the obj reader (see fuzz_targets.hpp).
#include "tools/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  wt::fuzz::obj(data, size);
  return 0;
}
