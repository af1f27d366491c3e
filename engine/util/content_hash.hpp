#pragma once
// 64-bit FNV-1a over bytes and its hex form: stable across machines and compilers
// (std::hash is not). The run fingerprint and the texture cache's file names use it.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace wt {

inline std::uint64_t content_hash(std::string_view bytes,
                                  std::uint64_t seed = 0xcbf29ce484222325ull) {
  std::uint64_t h = seed;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

inline std::string hex64(std::uint64_t value) {  // 16 lower-case hex digits
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(value));
  return text;
}

}  // namespace wt
