// The texture system through OpenImageIO (texture_backend.hpp): conversion as maketx
// does it, and the shared TextureSystem's filtered lookups.
#include "engine/texture/texture_backend.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

namespace {

namespace fs = std::filesystem;

float srgb_decode(float e) {
  if (!(e > 0.0f)) return 0.0f;
  if (e <= 0.04045f) return e / 12.92f;
  return std::pow((e + 0.055f) / 1.055f, 2.4f);
}

class OiioBackend final : public wt::TextureBackend {
 public:
  // The process's shared TextureSystem, never destroyed: OpenImageIO 2.4's destroy() of
  // a private one deletes it through a mismatched type (AddressSanitizer's
  // new-delete-type-mismatch).
  OiioBackend() : ts_(OIIO::TextureSystem::create(true)) {
    ts_->attribute("autotile", 0);
    ts_->attribute("automip", 0);
    ts_->attribute("accept_untiled", 1);
    ts_->attribute("max_open_files", 64);
  }

  // Linear light, tiled 64 x 64, MIP-mapped, half floats, repeating; written under a
  // temporary name and renamed, so that runs converting the same file at once (chunks
  // rendered side by side) never read a half-written one.
  bool convert(const std::string& source, const std::string& target, int threads,
               std::string& why) override {
    OIIO::ImageBuf in(source);
    if (!in.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
      why = in.geterror();
      return false;
    }
    const OIIO::ImageSpec& spec = in.spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
      why = "no pixels";
      return false;
    }
    // Integer images are display-encoded (sRGB); float images hold light already. An
    // albedo above 1 would make interreflection gain energy: clamped, as Kd is.
    const bool encoded = !in.nativespec().format.is_floating_point();
    const int colour = std::min(spec.nchannels, spec.alpha_channel == 1 ? 1 : 3);
    const int keep = spec.nchannels >= 3 ? 3 : 1;
    const auto n =
        static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height);
    const auto nc = static_cast<std::size_t>(spec.nchannels);
    std::vector<float> pixels(n * nc);
    if (!in.get_pixels(in.roi(), OIIO::TypeDesc::FLOAT, pixels.data())) {
      why = in.geterror();
      return false;
    }
    OIIO::ImageBuf lin(
        OIIO::ImageSpec(spec.width, spec.height, keep, OIIO::TypeDesc::FLOAT));
    std::vector<float> out(n * static_cast<std::size_t>(keep));
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < keep; ++c) {
        float v = pixels[i * nc + static_cast<std::size_t>(std::min(c, colour - 1))];
        if (!std::isfinite(v)) v = 0.0f;
        out[i * static_cast<std::size_t>(keep) + static_cast<std::size_t>(c)] =
            encoded ? srgb_decode(v) : std::clamp(v, 0.0f, 1.0f);
      }
    lin.set_pixels(lin.roi(), OIIO::TypeDesc::FLOAT, out.data());
    OIIO::ImageSpec config;
    config.set_format(OIIO::TypeDesc::HALF);
    config.tile_width = config.tile_height = 64;
    config.attribute("wrapmodes", "periodic,periodic");
    config.attribute("compression", "zip");
    config.attribute("maketx:fileformatname", "openexr");
    config.attribute("maketx:filtername", "box");
    config.attribute("maketx:threads", threads);
    const std::string temporary =
        target + ".tmp" + std::to_string(static_cast<long>(::getpid())) + ".exr";
    std::stringstream log;
    std::error_code ec;
    if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, lin,
                                          temporary, config, &log)) {
      fs::remove(temporary, ec);
      why = OIIO::geterror();
      if (why.empty()) why = log.str();
      return false;
    }
    fs::rename(temporary, target, ec);
    if (ec) {
      fs::remove(temporary, ec);
      why = "cannot rename into " + target;
      return false;
    }
    return true;
  }

  void set_cache_bytes(std::size_t bytes) override {
    ts_->attribute("max_memory_MB",
                   std::max(1.0f, static_cast<float>(static_cast<double>(bytes) /
                                                     (1 << 20))));
  }

  void* open(const std::string& converted, int& channels, std::size_t& texel_bytes,
             std::string& why) override {
    OIIO::TextureSystem::TextureHandle* h =
        ts_->get_texture_handle(OIIO::ustring(converted));
    const OIIO::ImageSpec* spec = h ? ts_->imagespec(h, nullptr, 0) : nullptr;
    if (!spec) {
      why = ts_->geterror();
      return nullptr;
    }
    channels = spec->nchannels >= 3 ? 3 : 1;
    // The levels halve down to 1 x 1: 4/3 of the finest one's texels, in half floats.
    const auto finest = static_cast<std::size_t>(spec->width) *
                        static_cast<std::size_t>(spec->height) *
                        static_cast<std::size_t>(spec->nchannels) * spec->format.size();
    texel_bytes = finest + finest / 3;
    return h;
  }

  bool lookup(void* handle, int channels, float s, float t, float dsdx, float dtdx,
              float dsdy, float dtdy, float* rgb) override {
    auto* h = static_cast<OIIO::TextureSystem::TextureHandle*>(handle);
    OIIO::TextureOpt opt;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
    opt.mipmode = OIIO::TextureOpt::MipModeAniso;
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
    return ts_->texture(h, ts_->get_perthread_info(), opt, s, t, dsdx, dtdx, dsdy, dtdy,
                        channels, rgb);
  }

  std::size_t cache_bytes_in_use() override {
    long long used = 0;
    ts_->getattribute("stat:cache_memory_used", OIIO::TypeDesc::INT64, &used);
    return static_cast<std::size_t>(std::max(used, 0LL));
  }

 private:
  OIIO::TextureSystem* ts_;
};

}  // namespace

extern "C" wt::TextureBackend* wt_texture_backend() {
  static OiioBackend* backend = new OiioBackend();  // process-wide, never destroyed
  return backend;
}
