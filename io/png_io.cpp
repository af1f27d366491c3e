#include "io/png_io.hpp"

#include "engine/frame/display.hpp"
#include "engine/util/error.hpp"
#include "io/atomic_file.hpp"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace wt {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// The largest image read, as for --size: 16384 on a side and 2^28 pixels.
constexpr png_uint_32 kMaxSide = 16384;
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;

// libpng reports errors through longjmp; the message is kept here for the exception.
struct PngError {
  char message[256] = "";
  bool writing = false;
};
void on_error(png_structp png, png_const_charp msg) {
  auto* e = static_cast<PngError*>(png_get_error_ptr(png));
  // libpng's "Write Error" hides why fwrite failed (a full disk, EFBIG); errno still
  // says.
  if (e->writing && errno != 0)
    std::snprintf(e->message, sizeof(e->message), "%s", std::strerror(errno));
  else
    std::snprintf(e->message, sizeof(e->message), "%s", msg);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

// The setjmp must live in a plain C-style function with no objects needing destructors.
bool write_rows(std::FILE* f, int w, int h, int bits, const unsigned char* data,
                std::size_t row_bytes, std::vector<png_text>& text, PngError& err) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), bits,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  if (!text.empty()) png_set_text(png, info, text.data(), static_cast<int>(text.size()));
  // zlib level 2 and the Up filter: a rendered 640x480 frame writes in 18 ms for 305 kB,
  // against 91 ms for 301 kB at libpng's defaults (level 6, adaptive filters), 24 ms for
  // 309 kB at level 1 adaptive, 33 ms for 291 kB at level 3 Paeth (/tmp/pngb, atrium
  // frame 120). The writer must keep up with derived frames.
  png_set_compression_level(png, 2);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_write_info(png, info);
  if (bits == 16) png_set_swap(png);  // our samples are little-endian in memory
  for (int y = 0; y < h; ++y)
    png_write_row(png, data + static_cast<std::size_t>(y) * row_bytes);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

// `rows` belongs to the caller: a vector local to this function would leak when libpng
// longjmps out of it (found by tools/fuzz/fuzz_png). With `text`, only the text chunks
// before the image data are read into it, and no pixel.
bool read_rows(std::FILE* f, std::vector<unsigned char>& pixels,
               std::vector<png_bytep>& rows, int& w, int& h, int& bits, PngError& err,
               std::map<std::string, std::string>* text = nullptr) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  if (text) {
    png_textp chunks = nullptr;
    const int n = png_get_text(png, info, &chunks, nullptr);
    for (int i = 0; i < n; ++i)
      (*text)[chunks[i].key] = std::string(chunks[i].text, chunks[i].text_length);
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
  }
  // A header may claim up to a million on a side (libpng's limit); refuse what no frame
  // is before allocating for it.
  const png_uint_32 iw = png_get_image_width(png, info),
                    ih = png_get_image_height(png, info);
  if (iw > kMaxSide || ih > kMaxSide ||
      static_cast<std::uint64_t>(iw) * ih > kMaxPixels) {
    std::snprintf(err.message, sizeof(err.message),
                  "image too large (%ux%u; at most 16384 on a side and 2^28 pixels)",
                  static_cast<unsigned>(iw), static_cast<unsigned>(ih));
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_expand(png);  // palette, low-bit grey, tRNS -> 8-bit channels
  png_set_gray_to_rgb(png);
  png_set_strip_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  w = static_cast<int>(png_get_image_width(png, info));
  h = static_cast<int>(png_get_image_height(png, info));
  bits = png_get_bit_depth(png, info);
  if (bits == 16) png_set_swap(png);
  const std::size_t row = png_get_rowbytes(png, info);
  pixels.assign(row * static_cast<std::size_t>(h), 0);
  rows.assign(static_cast<std::size_t>(h), nullptr);
  for (int y = 0; y < h; ++y)
    rows[static_cast<std::size_t>(y)] = pixels.data() + static_cast<std::size_t>(y) * row;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}
}  // namespace

std::map<std::string, std::string> read_png_text(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw Error("'" + path + "': " + std::strerror(errno));
  PngError err;
  std::map<std::string, std::string> out;
  std::vector<unsigned char> pixels;
  std::vector<png_bytep> rows;
  int w = 0, h = 0, bits = 0;
  if (!read_rows(f.get(), pixels, rows, w, h, bits, err, &out))
    throw Error("'" + path + "': not a readable PNG (" +
                (err.message[0] ? std::string(err.message) : std::string("libpng failed")) +
                ")");
  return out;
}

void write_png(const std::string& path, const Plane<V3f>& rgb,
               const PngWriteOptions& options) {
  if (options.bits != 8 && options.bits != 16)
    throw Error("PNG '" + path + "': bit depth must be 8 or 16");
  const int w = rgb.width(), h = rgb.height();
  const int bytes = options.bits / 8;
  const std::size_t row =
      static_cast<std::size_t>(w) * 3 * static_cast<std::size_t>(bytes);
  std::vector<unsigned char> data(row * static_cast<std::size_t>(h));
  if (bytes == 1) {
    const Srgb8& srgb = Srgb8::table();
    for (std::size_t i = 0; i < rgb.size(); ++i)
      for (int c = 0; c < 3; ++c)
        data[3 * i + static_cast<std::size_t>(c)] = static_cast<unsigned char>(
            srgb.code(display_value(rgb[i][c], options.exposure)));
  } else {
    for (std::size_t i = 0; i < rgb.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        const float e = srgb_encode(display_value(rgb[i][c], options.exposure));
        const auto q = static_cast<unsigned>(std::lround(e * 65535.0f));
        unsigned char* out = data.data() + 2 * (3 * i + static_cast<std::size_t>(c));
        out[0] = static_cast<unsigned char>(q & 0xFFu);
        out[1] = static_cast<unsigned char>(q >> 8u);
      }
  }
  write_atomically(path, [&](const std::string& tmp) {
    File f(std::fopen(tmp.c_str(), "wb"));
    if (!f) throw Error(std::strerror(errno));
    PngError err;
    err.writing = true;
    errno = 0;
    // libpng keeps pointers into `options.text` until the write ends.
    std::vector<png_text> text;
    for (const auto& [key, value] : options.text) {
      png_text t{};
      t.compression = PNG_TEXT_COMPRESSION_NONE;
      t.key = const_cast<char*>(key.c_str());
      t.text = const_cast<char*>(value.c_str());
      t.text_length = value.size();
      text.push_back(t);
    }
    if (!write_rows(f.get(), w, h, options.bits, data.data(), row, text, err))
      throw Error(err.message[0] ? err.message : "libpng failed");
    if (std::fflush(f.get()) != 0 || std::ferror(f.get()))
      throw Error(std::strerror(errno));
  });
}

Plane<V3f> read_png(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw Error("'" + path + "': " + std::strerror(errno));
  unsigned char sig[8] = {};
  if (std::fread(sig, 1, 8, f.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    throw Error("'" + path + "': not a PNG file");
  std::rewind(f.get());
  std::vector<unsigned char> pixels;
  std::vector<png_bytep> rows;
  int w = 0, h = 0, bits = 8;
  PngError err;
  if (!read_rows(f.get(), pixels, rows, w, h, bits, err)) {
    // libpng says "Read Error" when the file ends early.
    const std::string why = std::feof(f.get()) ? "truncated: the file ends early"
                            : err.message[0]   ? err.message
                                               : "libpng failed";
    throw Error("'" + path + "': unreadable PNG (" + why + ")");
  }
  Plane<V3f> out(w, h);
  const float scale = bits == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const std::size_t k = 3 * i + static_cast<std::size_t>(c);
      const float e = bits == 16
                          ? static_cast<float>(pixels[2 * k] | (pixels[2 * k + 1] << 8))
                          : static_cast<float>(pixels[k]);
      out[i][c] = srgb_decode(e * scale);
    }
  return out;
}

}  // namespace wt
