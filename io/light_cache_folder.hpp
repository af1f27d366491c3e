#pragma once
// The indirect light kept as files in a folder (engine/trace/light_cache.hpp), one per
// key: `light-<key>.bin`. A file holds a header (magic, key, the gather's figures), each
// object's values as floats and a hash of all of it; a file that is short, of another
// key or whose hash differs is not used (the values are computed again and the file
// rewritten). Files appear by rename only, so render farm chunks that start together
// and write the same key each leave a whole file (the same bytes).
#include "engine/trace/light_cache.hpp"

#include <string>

namespace wt {

class LightCacheFolder : public LightCache {
 public:
  explicit LightCacheFolder(std::string folder);  // created at the first store

  std::optional<IndirectLight::Values> load(std::uint64_t key,
                                            std::string& problem) override;
  bool store(std::uint64_t key, const IndirectLight::Values& values,
             std::string& problem) override;
  std::string where(std::uint64_t key) const override;

 private:
  std::string folder_;
};

}  // namespace wt
