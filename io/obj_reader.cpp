#include "io/obj_reader.hpp"

#include "engine/util/error.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace wt {

namespace fs = std::filesystem;

namespace {

// ---- What tinyobjloader lets through
// --------------------------------------------------- It reads "nan" or "abc" as 0 and
// keeps 1e400 as inf, drops polygons with an index out of range (or passes a triangle's
// through) with only a warning naming the last line. One pass over the text finds these
// with their line numbers first.

std::vector<std::string_view> split_ws(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool finite_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // from_chars takes no '+'
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
}

// tinyobjloader stores floats: 1e39 is a finite double but becomes inf.
bool float_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() &&
         std::abs(v) <= std::numeric_limits<float>::max();
}

std::string at(const std::string& file, std::size_t line) {
  return file + ":" + std::to_string(line) + ": ";
}

// The image file a texture statement names ("map_Kd [options] name"), found in `dir`;
// empty when it is not there. Exporters write options before the name, names with
// spaces, and Windows separators ("textures\\wood.png"): each reading is tried in turn.
std::string texture_file(const fs::path& dir, const std::string& arguments) {
  // MTL texture options and how many values follow each.
  static const std::pair<const char*, int> kOptions[] = {
      {"-blendu", 1}, {"-blendv", 1}, {"-bm", 1},   {"-boost", 1}, {"-cc", 1},
      {"-clamp", 1},  {"-imfchan", 1}, {"-mm", 2},  {"-o", 3},     {"-s", 3},
      {"-t", 3},      {"-texres", 1},  {"-type", 1}};
  std::vector<std::string_view> tok = split_ws(arguments);
  std::size_t i = 0;
  while (i < tok.size()) {
    const auto it = std::find_if(std::begin(kOptions), std::end(kOptions),
                                 [&](const auto& o) { return tok[i] == o.first; });
    if (it == std::end(kOptions)) break;
    i += 1 + static_cast<std::size_t>(it->second);
  }
  if (i >= tok.size()) return {};
  const std::string rest(tok[i].data(), static_cast<std::size_t>(tok.back().data() +
                                                                tok.back().size() -
                                                                tok[i].data()));
  std::vector<std::string> names{rest, std::string(tok.back())};
  for (std::size_t k = 0, n = names.size(); k < n; ++k) {
    std::string s = names[k];
    std::replace(s.begin(), s.end(), '\\', '/');
    names.push_back(s);
  }
  for (const std::string& name : names) {
    std::error_code ec;
    const fs::path p = fs::path(name).is_absolute() ? fs::path(name) : dir / name;
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
  }
  return {};
}

// A NUL byte never occurs in an OBJ or MTL text; say "binary" rather than whatever the
// parser makes of the bytes.
void refuse_binary(const std::string& text, const std::string& file, const char* kind) {
  const std::size_t nul = text.find('\0');
  if (nul == std::string::npos) return;
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
  throw Error(at(file, static_cast<std::size_t>(line)) +
              "binary data (a NUL byte at offset " + std::to_string(nul) +
              "): not a text " + kind + " file");
}

// Calls f(line_number, tokens) for every non-empty line; lines end at \n, \r\n or a lone
// \r, as tinyobjloader counts them.
template <class F>
void for_each_line(const std::string& text, F f) {
  std::size_t line = 0, pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find_first_of("\r\n", pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + pos, end - pos);
    pos = end +
          (end + 1 < text.size() && text[end] == '\r' && text[end + 1] == '\n' ? 2 : 1);
    ++line;
    auto tok = split_ws(l);
    // A comment runs to the end of the line ("Ka 0.1 0.1 0.4 # Blue").
    const auto comment = std::find_if(
        tok.begin(), tok.end(), [](std::string_view t) { return t.front() == '#'; });
    tok.erase(comment, tok.end());
    if (!tok.empty()) f(line, tok);
  }
}

struct IndexCheck {
  const char* what;  // "vertex" or "normal"
  long count = 0;    // defined so far
  long max_forward =
      0;  // largest positive index seen (checked against the total at the end)
  std::size_t max_line = 0;
};

void check_index(std::string_view s, IndexCheck& c, const std::string& file,
                 std::size_t line) {
  long idx = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), idx);
  if (ec != std::errc() || end == s.data())
    return;  // malformed: tinyobjloader reports it
  if (idx < 0 && c.count + idx < 0)
    throw Error(file + ":" + std::to_string(line) + ": " + c.what + " index " +
                std::to_string(idx) + " out of range (" + std::to_string(c.count) +
                " defined before this line)");
  if (idx > c.max_forward) {
    c.max_forward = idx;
    c.max_line = line;
  }
}

void check_face(std::string_view corner, IndexCheck& v, IndexCheck& vn,
                const std::string& file, std::size_t line) {
  const std::size_t s1 = corner.find('/');
  check_index(corner.substr(0, s1), v, file, line);
  if (s1 == std::string_view::npos) return;
  const std::size_t s2 = corner.find('/', s1 + 1);
  if (s2 != std::string_view::npos) check_index(corner.substr(s2 + 1), vn, file, line);
}

void check_total(const IndexCheck& c, const std::string& file) {
  if (c.max_forward > c.count)
    throw Error(file + ":" + std::to_string(c.max_line) + ": " + c.what + " index " +
                std::to_string(c.max_forward) + " out of range (the file has " +
                std::to_string(c.count) + ")");
}

void prescan(const std::string& text, const std::string& file) {
  refuse_binary(text, file, "OBJ");
  IndexCheck v{"vertex"}, vn{"normal"};
  for_each_line(text, [&](std::size_t line, const std::vector<std::string_view>& tok) {
    if (tok[0] == "v" || tok[0] == "vn") {
      if (tok.size() < 4)
        throw Error(at(file, line) + "'" + std::string(tok[0]) + "' needs 3 coordinates");
      for (std::size_t i = 1; i < tok.size(); ++i) {
        if (!finite_number(tok[i]))
          throw Error(at(file, line) + "coordinate '" + std::string(tok[i]) +
                      "' is not a finite number");
        if (!float_number(tok[i]))
          throw Error(at(file, line) + "coordinate '" + std::string(tok[i]) +
                      "' is out of the range of a float");
      }
      ++(tok[0] == "v" ? v : vn).count;
    } else if (tok[0] == "f") {
      // tinyobjloader drops a face of one or two corners without a word (a cut-off line).
      if (tok.size() < 4)
        throw Error(at(file, line) + "a face needs at least 3 corners, got " +
                    std::to_string(tok.size() - 1));
      for (std::size_t i = 1; i < tok.size(); ++i) check_face(tok[i], v, vn, file, line);
    }
  });
  check_total(v, file);
  check_total(vn, file);
}

// The numeric prefix of a token with trailing garbage ("0.0000c" -> "0.0000"), when it
// is a finite float; empty otherwise.
std::string_view number_prefix(std::string_view s) {
  std::string_view t = s;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end == t.data() || !std::isfinite(v) ||
      std::abs(v) > std::numeric_limits<float>::max())
    return {};
  return s.substr(0, static_cast<std::size_t>(end - s.data()));
}

// The statements of the MTL format (and this renderer's two_sided); anything else is
// ignored with a warning.
bool known_mtl_statement(const std::string& key) {
  static const char* const kKnown[] = {
      "newmtl", "Ka",    "Kd",   "Ks",    "Ke",     "Tf",   "Ns",        "Ni", "d",
      "Tr",     "illum", "bump", "disp",  "decal",  "refl", "sharpness", "Pr", "Pm",
      "Ps",     "Pc",    "Pcr",  "aniso", "anisor", "norm", "two_sided"};
  if (key.rfind("map_", 0) == 0) return true;
  return std::find(std::begin(kKnown), std::end(kKnown), key) != std::end(kKnown);
}

// What exporters really write, read as they meant it, each with a warning naming the
// file and line: a number with trailing garbage ("0.0000c": its numeric prefix), a name
// after extra spaces ("newmtl  Name": Name), an unknown statement (ignored). What the
// renderer reads must still be numbers: a word where a number belongs, NaN, a value past
// a float, or a colour of two numbers is refused (tinyobjloader reads "abc" as 0, keeps
// 1e400 as inf, and "Kd r g" as (r, g, 0)). "Kd r" is the format's grey (r, r, r).
// Returns the text tinyobjloader is to parse, one line for each of the file's.
std::string prescan_mtl(const std::string& text, const std::string& file) {
  refuse_binary(text, file, "MTL");
  std::size_t maps = 0, forgiven = 0, unknown = 0;
  std::string first_map, first_forgiven, first_unknown;
  std::string out;
  out.reserve(text.size() + 64);
  std::size_t emitted = 0;  // lines written to `out`
  for_each_line(text, [&](std::size_t line, const std::vector<std::string_view>& tok) {
    while (emitted + 1 < line) {  // the empty and comment lines before this one
      out += '\n';
      ++emitted;
    }
    // The line as written from its first word to its last (a comment dropped).
    const auto span = [&](std::size_t from) {
      return std::string(tok[from].data(),
                         static_cast<std::size_t>(tok.back().data() + tok.back().size() -
                                                  tok[from].data()));
    };
    const std::string key(tok[0]);
    // The statements read as numbers: a colour (3 numbers, or 1 for a grey) or one value.
    bool colour = false, scalar = false;
    std::size_t first = 1;
    if (key == "Ka" || key == "Kd" || key == "Ks" || key == "Ke" || key == "Tf") {
      colour =
          !(tok.size() > 1 && (tok[1] == "spectral" || tok[1] == "xyz"));  // not read
    } else if (key == "Ns" || key == "Ni" || key == "d" || key == "Tr" ||
               key == "illum") {
      scalar = true;
      if (key == "d" && tok.size() > 1 && tok[1] == "-halo") first = 2;
    } else if (key == "map_Kd" && tok.size() > 1) {
      // Rendered (engine/texture/texture_maps.hpp); a file that is not there is the
      // material's Kd alone.
      if (texture_file(fs::path(file).parent_path(), span(1)).empty())
        std::cerr << "warning: " << at(file, line) << "texture '"
                  << std::string(tok.back())
                  << "' not found: the material uses its Kd colour alone\n";
    } else if (key.rfind("map_", 0) == 0 || key == "bump" || key == "disp" ||
               key == "decal" || key == "refl") {
      if (maps++ == 0)
        first_map = at(file, line) + key + " '" + std::string(tok.back()) + "'";
    } else if (key != "newmtl" && !known_mtl_statement(key) && unknown++ == 0) {
      first_unknown = at(file, line) + "unknown statement '" + key + "'";
    }
    if (key == "newmtl" && tok.size() > 1) {
      // tinyobjloader keeps the spaces after the keyword in the name ("newmtl  Name" is
      // then not found by "usemtl Name"): the name is the rest of the line, trimmed,
      // inner spaces kept.
      out += "newmtl " + span(1);
    } else if (colour || scalar) {
      const std::size_t n = tok.size() - std::min(first, tok.size());
      if (scalar ? n != 1 : (n != 1 && n != 3))
        throw Error(at(file, line) + "'" + key + "' needs " +
                    (colour ? "3 numbers (r g b), or 1 for a grey" : "1 number") +
                    ", got " + std::to_string(n));
      std::vector<std::string> words(tok.begin(), tok.end());
      for (std::size_t i = first; i < words.size(); ++i) {
        if (finite_number(words[i]) && float_number(words[i])) continue;
        const std::string_view prefix = number_prefix(words[i]);
        if (prefix.empty())  // a word, NaN, or past a float: it cannot mean a number
          throw Error(at(file, line) + "'" + key + "' value '" + words[i] +
                      "' is not a finite number");
        if (forgiven++ == 0)
          first_forgiven = at(file, line) + "'" + key + "' value '" + words[i] +
                           "' read as " + std::string(prefix);
        words[i] = std::string(prefix);
      }
      if (colour && n == 1) words.insert(words.end(), {words[1], words[1]});
      for (std::size_t i = 0; i < words.size(); ++i) out += (i ? " " : "") + words[i];
    } else {
      out += span(0);  // as written (a texture's file name keeps its spaces)
    }
    out += '\n';
    ++emitted;
  });
  if (maps > 0)
    std::cerr << "warning: " << first_map
              << (maps > 1 ? " and " + std::to_string(maps - 1) + " more texture maps"
                           : std::string())
              << ": only map_Kd is rendered (the others' materials use their Ks, Ke and "
                 "d values)\n";
  if (forgiven > 0)
    std::cerr << "warning: " << first_forgiven << " (trailing characters ignored"
              << (forgiven > 1 ? "; " + std::to_string(forgiven - 1) + " more such values"
                               : std::string())
              << ")\n";
  if (unknown > 0)
    std::cerr << "warning: " << first_unknown << " ignored"
              << (unknown > 1 ? " (and " + std::to_string(unknown - 1) + " more)"
                              : std::string())
              << "\n";
  return out;
}

// ---- MTL
// --------------------------------------------------------------------------------

// Loads mtllib files beside the OBJ and remembers the ones that are missing:
// tinyobjloader would only warn and fall back to its default material.
class MtlLibrary : public tinyobj::MaterialReader {
 public:
  explicit MtlLibrary(fs::path dir) : dir_(std::move(dir)) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* names, std::string* warn,
                  std::string* err) override {
    const std::string path = (dir_ / name).string();
    std::error_code ec;
    std::ifstream in(path, std::ios::binary);
    if (!fs::is_regular_file(path, ec) || !in) {
      missing_.push_back(path);
      return false;
    }
    std::ostringstream text;
    text << in.rdbuf();
    // An exception would have to cross tinyobjloader; it is kept and thrown after it.
    std::string cleaned;
    try {
      cleaned = prescan_mtl(text.str(), path);
    } catch (const Error& e) {
      if (refused_.empty()) refused_ = e.what();
      return false;
    }
    std::istringstream parsed(cleaned);
    tinyobj::LoadMtl(names, materials, &parsed, warn, err);
    return true;
  }
  const std::vector<std::string>& missing() const { return missing_; }
  const std::string& refused() const { return refused_; }

 private:
  fs::path dir_;
  std::vector<std::string> missing_;
  std::string refused_;
};

V3f rgb(const tinyobj::real_t c[3]) { return {float(c[0]), float(c[1]), float(c[2])}; }
float max_of(const V3f& c) { return std::max({c.x, c.y, c.z}); }
float min_of(const V3f& c) { return std::min({c.x, c.y, c.z}); }
bool finite(const V3f& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
V3f clamp01(const V3f& c) {
  return {std::clamp(c.x, 0.0f, 1.0f), std::clamp(c.y, 0.0f, 1.0f),
          std::clamp(c.z, 0.0f, 1.0f)};
}

// The classes of obj_reader.hpp, tested in its order.
Material convert(const tinyobj::material_t& m, const std::string& file) {
  const V3f kd = rgb(m.diffuse), ks = rgb(m.specular), ke = rgb(m.emission),
            tf = rgb(m.transmittance);
  const float ns = float(m.shininess), ni = float(m.ior), d = float(m.dissolve);
  if (!finite(kd) || !finite(ks) || !finite(ke) || !finite(tf) || !std::isfinite(ns) ||
      !std::isfinite(ni) || !std::isfinite(d))
    throw Error(file + ": material '" + m.name + "' has a value that is not finite");
  // tinyobjloader leaves Tf at 0 when the file has none; an all-black filter means
  // "absent".
  const bool has_tf = max_of(tf) > 0.0f;
  Material out;
  out.name = m.name;
  // Albedo above 1 would make interreflection gain energy.
  out.diffuse = clamp01(kd);
  out.exponent = std::max(ns, 1.0f);
  if (max_of(ke) > 0.0f) {
    out.kind = MaterialClass::Emissive;
    out.emission = V3f(std::max(ke.x, 0.0f), std::max(ke.y, 0.0f), std::max(ke.z, 0.0f));
    // One-sided as OBJ faces are; "two_sided 1" (a statement other readers skip) makes
    // the emitter light both sides.
    if (const auto it = m.unknown_parameter.find("two_sided");
        it != m.unknown_parameter.end())
      out.two_sided = it->second == "1" || it->second == "on" || it->second == "true";
  } else if (m.illum == 4 || m.illum == 6 || m.illum == 7 || d < 1.0f ||
             (has_tf && min_of(tf) < 1.0f && ni > 1.0f)) {
    out.kind = MaterialClass::Glass;
    out.specular = clamp01(ks);
    // Ni defaults to 1 in tinyobjloader, which would make a glass that does not refract.
    out.ior = ni > 1.0f ? ni : 1.5f;
    // Tf filters the light through; without it, the dissolve's transparency 1 - d does
    // (opaque d = 1 with an explicit glass illum means clear glass).
    out.transmission = has_tf     ? clamp01(tf)
                       : d < 1.0f ? V3f(std::max(1.0f - d, 0.0f))
                                  : V3f(1.0f);
  } else if (m.illum == 3 || m.illum == 5) {
    out.kind = MaterialClass::Mirror;
    // A mirror authored without Ks gets a silvered reflectance rather than black.
    out.specular = max_of(ks) > 0.0f ? clamp01(ks) : V3f(0.9f);
  } else if (max_of(ks) >= 0.3f && ns >= 10.0f) {
    out.kind = MaterialClass::Glossy;
    out.specular = clamp01(ks);
  } else {
    // A weak lobe's energy goes into the albedo (hue kept, capped below 1 so light still
    // decays between bounces).
    V3f sum = kd + V3f(std::max(ks.x, 0.0f), std::max(ks.y, 0.0f), std::max(ks.z, 0.0f));
    if (max_of(sum) > 0.95f) sum *= 0.95f / max_of(sum);
    out.diffuse = clamp01(sum);
  }
  return out;
}

// ---- Meshes
// -----------------------------------------------------------------------------

struct Transform {
  double scale;
  bool z_up;
  // (x, y, z) -> (x, z, -y) is a rotation (determinant +1): windings and normals survive.
  V3d rotate(const V3d& v) const { return z_up ? V3d(v.x, v.z, -v.y) : v; }
  V3d point(const V3d& p) const { return rotate(p * scale); }
};

// A corner is shared by position and file normal, or, for faces without normals, by
// position and quantised flat normal: coplanar faces share, a crease splits.
struct VertexKey {
  int position;
  int normal;  // -1: flat
  int qx, qy, qz;
  int texcoord = -1;  // kept on textured meshes only
  bool operator==(const VertexKey&) const = default;
};

struct VertexKeyHash {
  std::size_t operator()(const VertexKey& k) const {
    std::size_t h = std::hash<int>()(k.position);
    for (int v : {k.normal, k.qx, k.qy, k.qz, k.texcoord}) h = h * 1000003u ^ std::hash<int>()(v);
    return h;
  }
};

class MeshBuilder {
 public:
  // textured: the material has a texture map, so corners keep texture coordinates.
  MeshBuilder(std::string name, std::uint32_t material, bool textured)
      : textured_(textured) {
    mesh_.name = std::move(name);
    mesh_.material = material;
  }
  bool textured() const { return textured_; }
  void corner(const VertexKey& key, const V3d& p, const V3d& n, const V2f& uv = {0, 0}) {
    const auto [it, added] =
        index_.try_emplace(key, static_cast<std::uint32_t>(mesh_.positions.size()));
    if (added) {
      mesh_.positions.emplace_back(float(p.x), float(p.y), float(p.z));
      mesh_.normals.emplace_back(float(n.x), float(n.y), float(n.z));
      if (textured_) mesh_.texcoords.push_back(uv);
    }
    any_texcoord_ |= key.texcoord >= 0;
    mesh_.indices.push_back(it->second);
  }
  // Faces without texture coordinates show the material's Kd alone.
  Mesh take() {
    if (!any_texcoord_) mesh_.texcoords.clear();
    return std::move(mesh_);
  }

 private:
  Mesh mesh_;
  bool textured_ = false;
  bool any_texcoord_ = false;
  std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> index_;
};

int quantise(double c) { return static_cast<int>(std::lround(c * 4096.0)); }

struct Loaded {
  const tinyobj::attrib_t& attrib;
  const Transform& xf;
  const std::string& file;
};

V3d attrib3(const std::vector<tinyobj::real_t>& a, int i) {
  const auto k = static_cast<std::size_t>(i) * 3;
  return {double(a[k]), double(a[k + 1]), double(a[k + 2])};
}

// Adds the triangles of `faces` (offsets into the shape's index list); returns the count
// of degenerate ones dropped.
std::size_t add_faces(MeshBuilder& mb, const tinyobj::mesh_t& m,
                      const std::vector<std::size_t>& faces, const Loaded& in,
                      const std::string& object) {
  const int nv = static_cast<int>(in.attrib.vertices.size() / 3);
  const int nn = static_cast<int>(in.attrib.normals.size() / 3);
  const int nt = static_cast<int>(in.attrib.texcoords.size() / 2);
  std::size_t dropped = 0;
  for (std::size_t base : faces) {
    tinyobj::index_t idx[3];
    V3d p[3];
    for (int c = 0; c < 3; ++c) {
      idx[c] = m.indices[base + c];
      if (idx[c].vertex_index < 0 || idx[c].vertex_index >= nv ||
          idx[c].normal_index >= nn)
        throw Error(in.file + ": object '" + object + "': index out of range");
      p[c] = in.xf.point(attrib3(in.attrib.vertices, idx[c].vertex_index));
      for (const double coord : {p[c].x, p[c].y, p[c].z})
        if (!(std::abs(coord) <= std::numeric_limits<float>::max()))
          throw Error(in.file + ": object '" + object + "': vertex " +
                      std::to_string(idx[c].vertex_index + 1) + " times --scale " +
                      std::to_string(in.xf.scale) + " is out of the range of a float");
    }
    const V3d e1 = p[1] - p[0], e2 = p[2] - p[0];
    const V3d cross = e1.cross(e2);
    // Collinear corners (sine of the corner angle at float precision) have no normal.
    if (!(cross.length() > 1e-7 * e1.length() * e2.length())) {
      ++dropped;
      continue;
    }
    const V3d flat = cross.normalized();
    const bool has_normals =
        idx[0].normal_index >= 0 && idx[1].normal_index >= 0 && idx[2].normal_index >= 0;
    for (int c = 0; c < 3; ++c) {
      int vt = -1;
      V2f uv(0, 0);
      if (mb.textured() && idx[c].texcoord_index >= 0) {
        vt = idx[c].texcoord_index;
        if (vt >= nt)
          throw Error(in.file + ": object '" + object + "': texture coordinate index " +
                      std::to_string(vt + 1) + " out of range (the file has " +
                      std::to_string(nt) + ")");
        const auto k = static_cast<std::size_t>(vt) * 2;
        uv = V2f(float(in.attrib.texcoords[k]), float(in.attrib.texcoords[k + 1]));
        if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
          throw Error(in.file + ": object '" + object + "': texture coordinate " +
                      std::to_string(vt + 1) + " is not a finite number");
      }
      if (has_normals) {
        V3d n = in.xf.rotate(attrib3(in.attrib.normals, idx[c].normal_index));
        n = n.length() > 0 ? n.normalized() : flat;  // a zero vn has no direction to give
        mb.corner({idx[c].vertex_index, idx[c].normal_index, 0, 0, 0, vt}, p[c], n, uv);
      } else {
        mb.corner({idx[c].vertex_index, -1, quantise(flat.x), quantise(flat.y),
                   quantise(flat.z), vt},
                  p[c], flat, uv);
      }
    }
  }
  return dropped;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string one_line(std::string s) {
  s = trimmed(s);
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

struct ObjData {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
};

ObjData parse(const std::string& path, const std::string& text) {
  ObjData d;
  std::string warn, err;
  MtlLibrary library(fs::path(path).parent_path());
  std::istringstream in(text);
  const bool ok = tinyobj::LoadObj(&d.attrib, &d.shapes, &d.materials, &warn, &err, &in,
                                   &library, true, false);
  if (!library.refused().empty()) throw Error(library.refused());
  if (!library.missing().empty())
    throw Error(path + ": material library '" + library.missing().front() +
                "' not found");
  if (!ok || !err.empty())
    throw Error(path + ": " + one_line(err.empty() ? "cannot parse" : err));
  // prescan() finds these first with their lines; this is the net under it (texture
  // coordinates are not used, so their indices may be wrong).
  for (const char* bad : {"Vertex indices out of bounds",
                          "Vertex normal indices out of bounds", "invalid vertex index"})
    if (warn.find(bad) != std::string::npos) throw Error(path + ": " + one_line(warn));
  // Unknown usemtl names fall back to the default material; say so once per name.
  std::set<std::string> said;
  std::istringstream lines(warn);
  for (std::string w; std::getline(lines, w);)
    if (w.find("not found in .mtl") != std::string::npos && said.insert(w).second)
      std::cerr << "warning: " << path << ": " << w << "\n";
  return d;
}

// Offsets of a shape's triangles by material (-1: none or unknown), in order of each
// material's first face: deterministic ids.
std::vector<std::pair<int, std::vector<std::size_t>>> faces_by_material(
    const tinyobj::mesh_t& m, std::size_t material_count) {
  std::vector<std::pair<int, std::vector<std::size_t>>> groups;
  std::size_t offset = 0;
  for (std::size_t f = 0; f < m.num_face_vertices.size(); ++f) {
    const std::size_t n = m.num_face_vertices[f];
    if (n == 3) {
      int id = f < m.material_ids.size() ? m.material_ids[f] : -1;
      if (id < 0 || static_cast<std::size_t>(id) >= material_count) id = -1;
      auto it = std::find_if(groups.begin(), groups.end(),
                             [id](const auto& g) { return g.first == id; });
      if (it == groups.end()) it = groups.insert(groups.end(), {id, {}});
      it->second.push_back(offset);
    }
    offset += n;
  }
  return groups;
}

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path + ": is a folder, not an OBJ file");
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": no such OBJ file");
  std::ifstream f(path, std::ios::binary);
  std::ostringstream buf;
  buf << f.rdbuf();
  if (!f) throw Error(path + ": cannot read OBJ file");
  return buf.str();
}

}  // namespace

Scene read_obj(const std::string& path, const ObjOptions& options) {
  if (!std::isfinite(options.scale) || !(options.scale > 0))
    throw Error(path + ": scale must be a finite number > 0, got " +
                std::to_string(options.scale));
  const std::string text = read_text(path);
  prescan(text, path);
  const ObjData obj = parse(path, text);
  const auto& mtl = obj.materials;

  Scene scene;
  scene.name = fs::path(path).stem().string();
  for (const tinyobj::material_t& m : mtl) scene.materials.push_back(convert(m, path));
  // map_Kd files, each once (prescan_mtl warned about the ones not found).
  for (std::size_t k = 0; k < mtl.size(); ++k) {
    Material& m = scene.materials[k];
    if (mtl[k].diffuse_texname.empty() || m.kind == MaterialClass::Emissive) continue;
    const std::string file =
        texture_file(fs::path(path).parent_path(), mtl[k].diffuse_texname);
    if (file.empty()) continue;
    const auto it =
        std::find(scene.texture_files.begin(), scene.texture_files.end(), file);
    m.diffuse_map = static_cast<std::int32_t>(it - scene.texture_files.begin());
    if (it == scene.texture_files.end()) scene.texture_files.push_back(file);
  }
  const auto default_material = static_cast<std::uint32_t>(scene.materials.size());
  bool default_used = false;

  const Transform xf{options.scale, options.up == UpAxis::Z};
  const Loaded loaded{obj.attrib, xf, path};
  std::size_t dropped = 0;
  for (std::size_t s = 0; s < obj.shapes.size(); ++s) {
    const tinyobj::mesh_t& m = obj.shapes[s].mesh;
    const std::string group = obj.shapes[s].name.empty() ? "shape" + std::to_string(s)
                                                         : trimmed(obj.shapes[s].name);
    const auto groups = faces_by_material(m, mtl.size());
    for (const auto& [id, faces] : groups) {
      const std::uint32_t material =
          id < 0 ? default_material : static_cast<std::uint32_t>(id);
      default_used |= id < 0;
      const std::string name =
          groups.size() == 1
              ? group
              : group + "/" + (id < 0 ? std::string("default") : mtl[id].name);
      MeshBuilder mb(name, material,
                     material < scene.materials.size() &&
                         scene.materials[material].diffuse_map >= 0);
      dropped += add_faces(mb, m, faces, loaded, name);
      Mesh mesh = mb.take();
      if (!mesh.indices.empty()) scene.objects.push_back(std::move(mesh));
    }
  }
  if (default_used) {
    Material grey;
    grey.name = "default";
    scene.materials.push_back(grey);
  }
  if (dropped > 0)
    std::cerr << "warning: " << path << ": dropped " << dropped
              << " degenerate triangles\n";
  if (scene.triangle_count() == 0) throw Error(path + ": no triangles (empty scene)");
  try {
    scene.validate();
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return scene;
}

}  // namespace wt
