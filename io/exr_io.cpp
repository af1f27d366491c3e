#include "io/exr_io.hpp"

#include "engine/util/error.hpp"
#include "io/atomic_file.hpp"

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfMatrixAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfVecAttribute.h>

#include <algorithm>
#include <filesystem>
#include <vector>

namespace wt {

namespace {
constexpr const char* kEye = "walkthrough.eye";
constexpr const char* kRotation = "walkthrough.worldToCameraRotation";
constexpr const char* kFocal = "walkthrough.focalPixels";
constexpr const char* kFrame = "walkthrough.frame";

std::map<std::string, std::string> exr_header_text(const Imf::Header& header) {
  std::map<std::string, std::string> text;
  for (auto it = header.begin(); it != header.end(); ++it)
    if (const auto* a = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
      text[it.name()] = a->value();
  return text;
}

Imf::Slice slice_of(Imf::PixelType type, char* base, std::size_t xstride, int width) {
  return Imf::Slice(type, base, xstride, xstride * static_cast<std::size_t>(width));
}
}  // namespace

void write_exr(const std::string& path, const Frame& frame,
               const ExrWriteOptions& options) {
  const int w = frame.width(), h = frame.height();
  write_atomically(path, [&](const std::string& tmp) {
    Imf::Header header(w, h);
    // RLE: the writer shares two cores with the renderer. A 640x480 frame with its 11
    // channels (the flow in float, whose low bits are noise to a compressor) writes in
    // 65-75 ms for 9.2-9.3 MB, against 173-218 ms for 4.8-6.4 MB with ZIP at level 1,
    // 260-290 ms for PIZ and 32-35 ms for 11.7 MB uncompressed (/tmp/exrb/r on atrium
    // and conference frames, issue 16).
    header.compression() = Imf::RLE_COMPRESSION;
    const Imf::PixelType color_type = options.float_color ? Imf::FLOAT : Imf::HALF;
    for (const char* c : {"R", "G", "B"})
      header.channels().insert(c, Imf::Channel(color_type));
    if (options.geometry) {
      header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
      header.channels().insert("id", Imf::Channel(Imf::UINT));
    }
    for (const auto& [name, plane] : options.extra)
      header.channels().insert(name, Imf::Channel(Imf::FLOAT));

    // The camera: the standard worldToCamera (OpenEXR's convention: a 4x4 row-vector
    // matrix) and our exact double-precision pose for tools that reproject.
    const Camera& cam = frame.camera;
    const Imath::M33d& r = cam.rotation;
    Imath::M44f world_to_camera;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) world_to_camera[j][i] = static_cast<float>(r[i][j]);
    const Imath::V3d t(-cam.eye.dot(cam.right()), -cam.eye.dot(cam.down()),
                       -cam.eye.dot(cam.forward()));
    world_to_camera[3][0] = static_cast<float>(t.x);
    world_to_camera[3][1] = static_cast<float>(t.y);
    world_to_camera[3][2] = static_cast<float>(t.z);
    Imf::addWorldToCamera(header, world_to_camera);
    header.insert(kEye, Imf::V3dAttribute(cam.eye));
    header.insert(kRotation, Imf::M33dAttribute(cam.rotation));
    header.insert(kFocal, Imf::DoubleAttribute(cam.focal));
    header.insert(kFrame, Imf::IntAttribute(frame.index));
    for (const auto& [key, value] : options.text)
      header.insert(key, Imf::StringAttribute(value));

    Imf::FrameBuffer fb;
    const Plane<V3f>& color = options.color ? *options.color : frame.color;
    if (color.width() != w || color.height() != h)
      throw Error("EXR '" + path + "': the colour plane differs from the frame's size");
    std::vector<half> half_color;
    std::vector<float> float_color;
    if (options.float_color) {
      float_color.resize(3 * color.size());
      for (std::size_t i = 0; i < color.size(); ++i)
        for (int c = 0; c < 3; ++c)
          float_color[3 * i + static_cast<std::size_t>(c)] = color[i][c];
      for (int c = 0; c < 3; ++c)
        fb.insert(c == 0   ? "R"
                  : c == 1 ? "G"
                           : "B",
                  slice_of(Imf::FLOAT, reinterpret_cast<char*>(float_color.data() + c),
                           3 * sizeof(float), w));
    } else {
      half_color.resize(3 * color.size());
      for (std::size_t i = 0; i < color.size(); ++i)
        for (int c = 0; c < 3; ++c)  // above 65504 a half is inf: an emitter of 1e6 stays
                                     // finite (--float keeps it)
          half_color[3 * i + static_cast<std::size_t>(c)] =
              half(std::min(color[i][c], static_cast<float>(HALF_MAX)));
      for (int c = 0; c < 3; ++c)
        fb.insert(c == 0   ? "R"
                  : c == 1 ? "G"
                           : "B",
                  slice_of(Imf::HALF, reinterpret_cast<char*>(half_color.data() + c),
                           3 * sizeof(half), w));
    }
    if (options.geometry) {
      fb.insert(
          "Z",
          slice_of(Imf::FLOAT,
                   const_cast<char*>(reinterpret_cast<const char*>(frame.depth.data())),
                   sizeof(float), w));
      fb.insert(
          "id",
          slice_of(Imf::UINT,
                   const_cast<char*>(reinterpret_cast<const char*>(frame.id.data())),
                   sizeof(std::uint32_t), w));
    }
    for (const auto& [name, plane] : options.extra)
      fb.insert(name,
                slice_of(Imf::FLOAT,
                         const_cast<char*>(reinterpret_cast<const char*>(plane->data())),
                         sizeof(float), w));
    Imf::OutputFile file(tmp.c_str(), header, 2);
    file.setFrameBuffer(fb);
    file.writePixels(h);
  });
}

ExrImage read_exr(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error("'" + path + "': no such file");
  try {
    Imf::InputFile file(path.c_str(), 1);
    const Imf::Header& header = file.header();
    const Imath::Box2i dw = header.dataWindow();
    if (dw != header.displayWindow())
      throw Error("'" + path +
                  "': data window differs from display window (unsupported)");
    // Widths in 64 bits: a corrupt header's window can span the whole int range.
    const long long w64 = static_cast<long long>(dw.max.x) - dw.min.x + 1,
                    h64 = static_cast<long long>(dw.max.y) - dw.min.y + 1;
    if (w64 <= 0 || h64 <= 0) throw Error("'" + path + "': empty image");
    if (w64 > 16384 || h64 > 16384 || w64 * h64 > (1ll << 28))
      throw Error("'" + path + "': image too large (" + std::to_string(w64) + "x" +
                  std::to_string(h64) + "; at most 16384 on a side and 2^28 pixels)");
    const int w = static_cast<int>(w64), h = static_cast<int>(h64);
    const Imf::ChannelList& channels = header.channels();
    for (const char* c : {"R", "G", "B"})
      if (!channels.findChannel(c))
        throw Error("'" + path + "': no channel " + std::string(c));

    ExrImage img;
    img.color = Plane<V3f>(w, h);
    std::vector<float> rgb(3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    Imf::FrameBuffer fb;
    // Slices are addressed from the data window's origin.
    const std::ptrdiff_t origin =
        static_cast<std::ptrdiff_t>(dw.min.x) + static_cast<std::ptrdiff_t>(dw.min.y) * w;
    auto base = [&](auto* data, std::size_t stride) {
      return reinterpret_cast<char*>(data) - origin * static_cast<std::ptrdiff_t>(stride);
    };
    for (int c = 0; c < 3; ++c)
      fb.insert(
          c == 0   ? "R"
          : c == 1 ? "G"
                   : "B",
          Imf::Slice(Imf::FLOAT, base(rgb.data() + c, 3 * sizeof(float)),
                     3 * sizeof(float), 3 * sizeof(float) * static_cast<std::size_t>(w)));
    for (auto it = channels.begin(); it != channels.end(); ++it) {
      const std::string name = it.name();
      if (name == "R" || name == "G" || name == "B") continue;
      if (name == "id" && it.channel().type == Imf::UINT) {
        img.id.emplace(w, h);
        fb.insert(name, Imf::Slice(Imf::UINT, base(img.id->data(), sizeof(std::uint32_t)),
                                   sizeof(std::uint32_t),
                                   sizeof(std::uint32_t) * static_cast<std::size_t>(w)));
        continue;
      }
      Plane<float>& plane =
          name == "Z" ? img.depth.emplace(w, h)
                      : img.channels.emplace(name, Plane<float>(w, h)).first->second;
      fb.insert(name,
                Imf::Slice(Imf::FLOAT, base(plane.data(), sizeof(float)), sizeof(float),
                           sizeof(float) * static_cast<std::size_t>(w)));
    }
    file.setFrameBuffer(fb);
    if (!file.isComplete())
      throw Error("'" + path + "': truncated (the file is incomplete)");
    file.readPixels(dw.min.y, dw.max.y);
    for (std::size_t i = 0; i < img.color.size(); ++i)
      img.color[i] = V3f(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);

    img.text = exr_header_text(header);
    const auto* eye = header.findTypedAttribute<Imf::V3dAttribute>(kEye);
    const auto* rot = header.findTypedAttribute<Imf::M33dAttribute>(kRotation);
    const auto* focal = header.findTypedAttribute<Imf::DoubleAttribute>(kFocal);
    if (eye && rot && focal) {
      Camera cam;
      cam.width = w;
      cam.height = h;
      cam.eye = eye->value();
      cam.rotation = rot->value();
      cam.focal = focal->value();
      cam.cx = 0.5 * w;
      cam.cy = 0.5 * h;
      img.camera = cam;
    }
    return img;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error("'" + path + "': not a readable OpenEXR file (" + e.what() + ")");
  }
}

std::map<std::string, std::string> read_exr_text(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error("'" + path + "': no such file");
  try {
    Imf::InputFile file(path.c_str(), 1);
    if (!file.isComplete())
      throw Error("'" + path + "': truncated (the file is incomplete)");
    return exr_header_text(file.header());
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error("'" + path + "': not a readable OpenEXR file (" + e.what() + ")");
  }
}

}  // namespace wt
