#include "io/obj_reader.hpp"

#include "engine/util/error.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <sstream>

#include "tests/temp_dir.hpp"

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace wt {
namespace {

namespace fs = std::filesystem;

class ObjReader : public wt::testing::TempDirTest {
 protected:
  Scene load(const std::string& obj, const ObjOptions& options = {}) {
    return read_obj(write("model.obj", obj), options);
  }
  // The message of read_obj's wt::Error, checked to name the OBJ file.
  std::string error_for(const std::string& obj, const ObjOptions& options = {}) {
    const std::string file = write("bad.obj", obj);
    try {
      read_obj(file, options);
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("bad.obj"), std::string::npos) << msg;
      return msg;
    }
    ADD_FAILURE() << "no error for:\n" << obj;
    return "";
  }
};

const Mesh* find(const Scene& s, const std::string& name) {
  for (const Mesh& m : s.objects)
    if (m.name == name) return &m;
  return nullptr;
}

bool contains(const std::string& msg, const std::string& part) {
  return msg.find(part) != std::string::npos;
}

const char* const kSquare = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

TEST_F(ObjReader, TriangulatesQuadsAndNgons) {
  const Scene s = load(std::string(kSquare) +
                       "v 2 0 0\nv 3 0 0\nv 3.5 1 0\nv 2.5 2 0\nv 1.5 1 0\n"
                       "g quad\nf 1 2 3 4\ng pentagon\nf 5 6 7 8 9\n");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].name, "quad");
  EXPECT_EQ(s.objects[0].triangle_count(), 2u);
  EXPECT_EQ(s.objects[0].positions.size(), 4u);  // coplanar: corners shared
  EXPECT_EQ(s.objects[1].name, "pentagon");
  EXPECT_EQ(s.objects[1].triangle_count(), 3u);
  EXPECT_EQ(s.objects[1].positions.size(), 5u);
  EXPECT_EQ(s.name, "model");
}

TEST_F(ObjReader, FlatNormalsShareCoplanarCornersAndSplitCreases) {
  // A unit cube of six quads without normals, counter-clockwise seen from outside.
  const Scene s = load(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "o cube\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n");
  ASSERT_EQ(s.objects.size(), 1u);
  const Mesh& m = s.objects[0];
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_EQ(m.positions.size(), 24u);  // each corner on 3 faces of different normal
  const Imath::V3f centre(0.5f, 0.5f, 0.5f);
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t i = m.indices[3 * t + c];
      EXPECT_NEAR(m.normals[i].length(), 1.0f, 1e-6f);
      // Outward: the normal points away from the centre, and is an axis.
      EXPECT_GT(m.normals[i].dot(m.positions[i] - centre), 0.0f);
      EXPECT_NEAR(
          std::abs(m.normals[i].x) + std::abs(m.normals[i].y) + std::abs(m.normals[i].z),
          1.0f, 1e-6f);
    }
  }
}

TEST_F(ObjReader, FileNormalsKeyVerticesByPositionAndNormalIndex) {
  const Scene s = load(std::string(kSquare) +
                       "vn 0 0 2\nvn 0 0.6 0.8\n"
                       "g shared\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n"
                       "g split\nf 1//1 2//1 3//1\nf 1//2 3//2 4//2\n");
  const Mesh* shared = find(s, "shared");
  const Mesh* split = find(s, "split");
  ASSERT_TRUE(shared && split);
  EXPECT_EQ(shared->positions.size(), 4u);
  EXPECT_EQ(split->positions.size(), 6u);
  EXPECT_NEAR((shared->normals[0] - Imath::V3f(0, 0, 1)).length(), 0.0f,
              1e-6f);  // normalised
  EXPECT_NEAR((split->normals.back() - Imath::V3f(0, 0.6f, 0.8f)).length(), 0.0f, 1e-6f);
}

TEST_F(ObjReader, ReadsCrlfLineEndings) {
  write("crlf.mtl", "newmtl red\r\nKd 0.8 0.1 0.1\r\n");
  const Scene s = load(
      "mtllib crlf.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\ng tri\r\nusemtl red\r\nf 1 2 "
      "3\r\n");
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].name, "tri");
  const Material& m = s.materials[s.objects[0].material];
  EXPECT_EQ(m.name, "red");
  EXPECT_FLOAT_EQ(m.diffuse.x, 0.8f);
}

// What exporters really write, read as they meant it (the issue's own examples): a
// number with trailing garbage, a name after two spaces, an unknown statement, the
// format's one-number grey. The truth is the same material written cleanly.
TEST_F(ObjReader, ForgivesWhatExportersWriteAndReadsItAsMeant) {
  write("messy.mtl",
        "# exported\n"
        "newmtl  Red   \n"
        "Ka 0.0000c 0 0\n"
        "Kd 0.8 0.1x 0.1\n"
        "sheen 0.3\n"
        "newmtl plain # a comment\n"
        "Kd 0.5\n");
  std::ostringstream warnings;  // the reader's warnings go to stderr
  std::streambuf* const stderr_buffer = std::cerr.rdbuf(warnings.rdbuf());
  const Scene s = load(std::string("mtllib messy.mtl\n") + kSquare +
                       "g a\nusemtl Red\nf 1 2 3\ng b\nusemtl plain\nf 1 3 4\n");
  std::cerr.rdbuf(stderr_buffer);
  ASSERT_EQ(s.objects.size(), 2u);
  const Material& red = s.materials[s.objects[0].material];
  EXPECT_EQ(red.name, "Red") << "the name after two spaces is found by usemtl";
  EXPECT_FLOAT_EQ(red.diffuse.x, 0.8f);
  EXPECT_FLOAT_EQ(red.diffuse.y, 0.1f) << "'0.1x' read as 0.1";
  EXPECT_FLOAT_EQ(red.diffuse.z, 0.1f);
  const Material& plain = s.materials[s.objects[1].material];
  EXPECT_EQ(plain.name, "plain");
  EXPECT_EQ(plain.diffuse, V3f(0.5f, 0.5f, 0.5f)) << "'Kd r' is the grey (r, r, r)";
  // Each forgiven reading is said, with its file and line.
  const std::string err = warnings.str();
  EXPECT_NE(err.find("messy.mtl:3: 'Ka' value '0.0000c' read as 0.0000"), std::string::npos)
      << err;
  EXPECT_NE(err.find("1 more such values"), std::string::npos) << err;
  EXPECT_NE(err.find("messy.mtl:5: unknown statement 'sheen' ignored"), std::string::npos)
      << err;
}

// map_Kd as exporters write it: options before the name, Windows separators, a name
// with spaces; each texture file listed once; corners split where their vt differ; a
// missing file warned with its line, the material then Kd alone; faces without vt Kd
// alone; a vt index past the file's refused.
TEST_F(ObjReader, ReadsDiffuseTextureMapsAndTheirCoordinates) {
  fs::create_directories(dir_ / "tex");
  write("tex/wood grain.png", "image bytes: the reader only finds the file");
  write("tex/stone.png", "image bytes");
  write("maps.mtl",
        "newmtl wood\nKd 1 1 1\nmap_Kd -s 2 2 1 -bm 0.5 tex/wood grain.png\n"
        "newmtl stone\nKd 0.5 0.5 0.5\nmap_Kd tex\\stone.png\n"
        "newmtl again\nmap_Kd tex/stone.png\n"
        "newmtl lost\nKd 0.3 0.3 0.3\nmap_Kd tex/lost.png\n");
  std::ostringstream warnings;
  std::streambuf* const stderr_buffer = std::cerr.rdbuf(warnings.rdbuf());
  const Scene s = load(std::string("mtllib maps.mtl\n") + kSquare +
                       "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                       "g w\nusemtl wood\nf 1/1 2/2 3/3\nf 1/5 3/3 4/4\n"
                       "g s\nusemtl stone\nf 1/1 2/2 3/3\n"
                       "g a\nusemtl again\nf 1 2 3\n"
                       "g l\nusemtl lost\nf 1/1 2/2 3/3\n");
  std::cerr.rdbuf(stderr_buffer);
  ASSERT_EQ(s.texture_files.size(), 2u) << "stone.png is listed once";
  EXPECT_NE(s.texture_files[0].find("wood grain.png"), std::string::npos);
  EXPECT_NE(s.texture_files[1].find("stone.png"), std::string::npos);
  ASSERT_EQ(s.objects.size(), 4u);
  const Mesh& wood = s.objects[0];
  EXPECT_EQ(s.materials[wood.material].diffuse_map, 0);
  // Corner 1 has two vt (1 and 5): two vertices; 3 shared.
  EXPECT_EQ(wood.positions.size(), 5u);
  ASSERT_EQ(wood.texcoords.size(), wood.positions.size());
  EXPECT_EQ(wood.texcoords[wood.indices[1]], V2f(1, 0));
  EXPECT_EQ(wood.texcoords[wood.indices[3]], V2f(0.5f, 0.5f));
  EXPECT_EQ(s.materials[s.objects[1].material].diffuse_map, 1);
  EXPECT_EQ(s.materials[s.objects[2].material].diffuse_map, 1);
  EXPECT_TRUE(s.objects[2].texcoords.empty()) << "faces without vt: Kd alone";
  EXPECT_EQ(s.materials[s.objects[3].material].diffuse_map, -1);
  const std::string err = warnings.str();
  EXPECT_NE(err.find("maps.mtl:11: texture 'tex/lost.png' not found: the material uses "
                     "its Kd colour alone"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("stone.png"), std::string::npos) << err;
  // A vt index the file does not have cannot mean anything.
  write("bad.mtl", "newmtl wood\nmap_Kd tex/stone.png\n");
  const std::string msg =
      error_for(std::string("mtllib bad.mtl\n") + kSquare + "vt 0 0\nusemtl wood\nf 1/1 2/1 3/7\n");
  EXPECT_NE(msg.find("texture coordinate index 7 out of range (the file has 1)"),
            std::string::npos)
      << msg;
}

TEST_F(ObjReader, ResolvesNegativeIndices) {
  const Scene s = load(
      "v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf -3 "
      "-2 -1\n");
  ASSERT_EQ(s.triangle_count(), 2u);
  const Mesh& m = s.objects[0];
  EXPECT_EQ(m.positions[m.indices[0]], Imath::V3f(0, 0, 0));
  EXPECT_EQ(m.positions[m.indices[5]], Imath::V3f(5, 6, 5));
}

TEST_F(ObjReader, SplitsAGroupByMaterialInOrderOfFirstUse) {
  write("two.mtl", "newmtl a\nKd 0.1 0.1 0.1\nnewmtl b\nKd 0.9 0.9 0.9\n");
  const Scene s = load(std::string("mtllib two.mtl\n") + kSquare +
                       "g wall\nusemtl b\nf 1 2 3\nusemtl a\nf 1 3 4\nusemtl b\nf 1 3 "
                       "2\ng floor\nusemtl a\nf 1 2 4\n");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].name, "wall/b");
  EXPECT_EQ(s.objects[0].triangle_count(), 2u);
  EXPECT_EQ(s.objects[1].name, "wall/a");
  EXPECT_EQ(s.objects[2].name, "floor");
  EXPECT_EQ(s.materials[s.objects[0].material].name, "b");
  EXPECT_EQ(s.materials[s.objects[1].material].name, "a");
  EXPECT_EQ(s.materials[s.objects[2].material].name, "a");
}

TEST_F(ObjReader, ClassesMaterialsByTheHeadersRules) {
  write(
      "classes.mtl",
      "newmtl lamp\nKe 5 5 4\nillum 7\n"  // Ke wins over everything
      "newmtl panel\nKe 1 1 1\ntwo_sided 1\n"  // lights both sides
      "newmtl glass4\nillum 4\n"
      "newmtl glass6\nillum 6\n"
      "newmtl glass7\nillum 7\nNi 2.5\nTf 0.1 0.2 0.3\n"
      "newmtl dissolve\nd 0.25\nillum 2\n"
      "newmtl tinted\nTf 0.8 0.9 1\nNi 1.3\nillum 2\n"
      "newmtl opaque_tf\nTf 1 1 1\nNi 1.5\nillum 2\nKd 0.5 0.5 0.5\n"  // the usual
                                                                       // exporter default
      "newmtl mirror3\nillum 3\nKs 0.9 0.9 0.9\n"
      "newmtl mirror5\nillum 5\n"
      "newmtl glossy\nKd 0.2 0.2 0.2\nKs 0.5 0.4 0.3\nNs 50\nillum 2\n"
      "newmtl weak_lobe\nKd 0.5 0.4 0.3\nKs 0.1 0.1 0.1\nNs 50\nillum 2\n"
      "newmtl broad_lobe\nKd 0.9 0.9 0.9\nKs 0.5 0.5 0.5\nNs 5\nillum 2\n"
      "newmtl matte\nKd 0.7 0.6 0.5\n");
  std::string obj = std::string("mtllib classes.mtl\n") + kSquare;
  const char* names[] = {"lamp",      "panel",      "glass4",     "glass6",  "glass7",  "dissolve",
                         "tinted",    "opaque_tf",  "mirror3", "mirror5", "glossy",
                         "weak_lobe", "broad_lobe", "matte"};
  for (const char* n : names)
    obj += std::string("g ") + n + "\nusemtl " + n + "\nf 1 2 3\n";
  const Scene s = load(obj);
  auto mat = [&](const std::string& n) -> const Material& {
    return s.materials[find(s, n)->material];
  };
  EXPECT_EQ(mat("lamp").kind, MaterialClass::Emissive);
  EXPECT_EQ(mat("lamp").emission, Imath::V3f(5, 5, 4));
  EXPECT_FALSE(mat("lamp").two_sided);  // OBJ faces are one-sided
  EXPECT_EQ(mat("panel").kind, MaterialClass::Emissive);
  EXPECT_TRUE(mat("panel").two_sided);
  EXPECT_EQ(mat("glass4").kind, MaterialClass::Glass);
  EXPECT_EQ(mat("glass4").transmission, Imath::V3f(1, 1, 1));
  EXPECT_FLOAT_EQ(mat("glass4").ior, 1.5f);
  EXPECT_EQ(mat("glass6").kind, MaterialClass::Glass);
  EXPECT_EQ(mat("glass7").kind, MaterialClass::Glass);
  EXPECT_FLOAT_EQ(mat("glass7").ior, 2.5f);
  EXPECT_NEAR((mat("glass7").transmission - Imath::V3f(0.1f, 0.2f, 0.3f)).length(), 0.0f,
              1e-6f);
  EXPECT_EQ(mat("dissolve").kind, MaterialClass::Glass);
  EXPECT_EQ(mat("dissolve").transmission, Imath::V3f(0.75f, 0.75f, 0.75f));
  EXPECT_EQ(mat("tinted").kind, MaterialClass::Glass);
  EXPECT_FLOAT_EQ(mat("tinted").ior, 1.3f);
  EXPECT_EQ(mat("opaque_tf").kind, MaterialClass::Diffuse);
  EXPECT_EQ(mat("mirror3").kind, MaterialClass::Mirror);
  EXPECT_FLOAT_EQ(mat("mirror3").specular.x, 0.9f);
  EXPECT_EQ(mat("mirror5").kind, MaterialClass::Mirror);
  EXPECT_GT(mat("mirror5").specular.x, 0.0f);  // no Ks: still reflects
  EXPECT_EQ(mat("glossy").kind, MaterialClass::Glossy);
  EXPECT_FLOAT_EQ(mat("glossy").exponent, 50.0f);
  EXPECT_FLOAT_EQ(mat("glossy").specular.y, 0.4f);
  EXPECT_FLOAT_EQ(mat("glossy").diffuse.x, 0.2f);
  EXPECT_EQ(mat("weak_lobe").kind, MaterialClass::Diffuse);
  EXPECT_NEAR(mat("weak_lobe").diffuse.x, 0.6f,
              1e-6f);  // the lobe folded into the albedo
  EXPECT_EQ(mat("weak_lobe").specular, Imath::V3f(0, 0, 0));
  EXPECT_EQ(mat("broad_lobe").kind, MaterialClass::Diffuse);
  EXPECT_LE(mat("broad_lobe").diffuse.x, 0.95f);  // capped below 1
  EXPECT_EQ(mat("matte").kind, MaterialClass::Diffuse);
  EXPECT_FLOAT_EQ(mat("matte").diffuse.y, 0.6f);
  EXPECT_TRUE(s.has_emitters());
  EXPECT_TRUE(s.has_view_dependent_materials());
}

TEST_F(ObjReader, FacesWithoutMaterialGetADefaultGrey) {
  write("one.mtl", "newmtl known\nKd 1 0 0\n");
  const Scene s = load(std::string("mtllib one.mtl\n") + kSquare +
                       "g bare\nf 1 2 3\ng unknown\nusemtl nosuch\nf 1 3 4\n");
  ASSERT_EQ(s.objects.size(), 2u);
  for (const Mesh& m : s.objects) {
    const Material& mat = s.materials[m.material];
    EXPECT_EQ(mat.name, "default") << m.name;
    EXPECT_EQ(mat.kind, MaterialClass::Diffuse);
    EXPECT_EQ(mat.diffuse, Imath::V3f(0.5f, 0.5f, 0.5f));
  }
  EXPECT_FALSE(s.has_emitters());
}

TEST_F(ObjReader, ScalesAndRotatesAZUpFileIntoYUp) {
  ObjOptions o;
  o.scale = 2;
  o.up = UpAxis::Z;
  // A floor triangle of a z-up file, counter-clockwise seen from above (+z), and one with
  // a file normal.
  const Scene s = read_obj(write("zup.obj",
                                 "v 1 2 3\nv 2 2 3\nv 1 3 3\nvn 0 0 1\ng flat\nf 1 2 "
                                 "3\ng normal\nf 1//1 2//1 3//1\n"),
                           o);
  const Mesh& flat = s.objects[0];
  EXPECT_EQ(flat.positions[flat.indices[0]], Imath::V3f(2, 6, -4));  // (x, z, -y) * 2
  EXPECT_EQ(flat.positions[flat.indices[1]], Imath::V3f(4, 6, -4));
  EXPECT_NEAR((flat.normals[0] - Imath::V3f(0, 1, 0)).length(), 0.0f,
              1e-6f);  // up stays up
  EXPECT_NEAR((s.objects[1].normals[0] - Imath::V3f(0, 1, 0)).length(), 0.0f, 1e-6f);
  // y-up keeps the coordinates, scaled.
  const Scene y = read_obj(write("yup.obj", "v 1 2 3\nv 2 2 3\nv 1 3 3\nf 1 2 3\n"),
                           {0.5, UpAxis::Y});
  EXPECT_EQ(y.objects[0].positions[0], Imath::V3f(0.5f, 1, 1.5f));
}

TEST_F(ObjReader, DropsDegenerateTrianglesAndKeepsTheRest) {
  const Scene s =
      load("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\ng g\nf 1 2 3\nf 1 1 2\nf 1 2 4\n");
  EXPECT_EQ(s.triangle_count(), 1u);
}

TEST_F(ObjReader, RefusesAMissingFile) {
  try {
    read_obj((dir_ / "absent.obj").string(), {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "absent.obj")) << e.what();
  }
}

TEST_F(ObjReader, RefusesAMissingMtlNamingIt) {
  const std::string msg =
      error_for(std::string("mtllib gone.mtl\n") + kSquare + "usemtl x\nf 1 2 3\n");
  EXPECT_TRUE(contains(msg, "gone.mtl")) << msg;
}

TEST_F(ObjReader, RefusesAMalformedFaceWithItsLine) {
  const std::string msg = error_for(std::string(kSquare) + "f 1 0 2\n");
  EXPECT_TRUE(contains(msg, "line 5")) << msg;
}

TEST_F(ObjReader, RefusesNonFiniteOrMissingCoordinatesWithTheirLine) {
  EXPECT_TRUE(
      contains(error_for("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n"), "bad.obj:3:"));
  EXPECT_TRUE(
      contains(error_for("v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n"), "bad.obj:3:"));
  EXPECT_TRUE(
      contains(error_for("v 0 0 0\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n"), "bad.obj:2:"));
  EXPECT_TRUE(contains(error_for("v 0 0 0\nv 1 0 x\nv 0 1 0\nf 1 2 3\n"),
                       "'x' is not a finite number"));
  EXPECT_TRUE(contains(error_for("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"), "bad.obj:2:"));
  EXPECT_TRUE(contains(error_for(std::string(kSquare) + "vn 0 nan 1\nf 1//1 2//1 3//1\n"),
                       "bad.obj:5:"));
}

TEST_F(ObjReader, RefusesIndicesOutOfRangeWithTheirLine) {
  const std::string positive =
      error_for(std::string(kSquare) + "f 1 2 3\nf 1 2 9\nf 1 3 4\n");
  EXPECT_TRUE(contains(positive, "bad.obj:6:") && contains(positive, "vertex index 9"))
      << positive;
  const std::string quad = error_for(std::string(kSquare) + "f 1 2 3 7\n");
  EXPECT_TRUE(contains(quad, "bad.obj:5:")) << quad;
  const std::string negative = error_for(std::string(kSquare) + "f -1 -2 -5\n");
  EXPECT_TRUE(contains(negative, "bad.obj:5:") && contains(negative, "-5")) << negative;
  const std::string normal =
      error_for(std::string(kSquare) + "vn 0 0 1\nf 1//1 2//2 3//1\n");
  EXPECT_TRUE(contains(normal, "normal index 2")) << normal;
}

TEST_F(ObjReader, RefusesAnEmptyScene) {
  EXPECT_TRUE(contains(error_for(kSquare), "empty scene"));
  EXPECT_TRUE(contains(error_for(""), "empty scene"));
  EXPECT_TRUE(contains(error_for("v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n"),
                       "empty scene"));  // all degenerate
}

TEST_F(ObjReader, RefusesANonPositiveScale) {
  EXPECT_TRUE(contains(
      error_for("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", {0.0, UpAxis::Y}), "scale"));
  EXPECT_TRUE(contains(
      error_for("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", {-1.0, UpAxis::Y}), "scale"));
}

TEST(ObjReaderShared, ClassesTheCornellSpheresAsMirrorAndGlassAndTheLightAsEmissive) {
  const std::string file = "../shared/scenes/cornell-box/CornellBox-Sphere.obj";
  if (!fs::exists(file)) {
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true") FAIL() << file << " is missing";
    GTEST_SKIP() << file << " is not here (../shared absent)";
  }
  const Scene s = read_obj(file, {});
  EXPECT_EQ(s.name, "CornellBox-Sphere");
  auto kind = [&](const std::string& name) {
    const Mesh* m = find(s, name);
    EXPECT_NE(m, nullptr) << name;
    return m ? s.materials[m->material].kind : MaterialClass::Diffuse;
  };
  EXPECT_EQ(kind("leftSphere"), MaterialClass::Mirror);
  EXPECT_EQ(kind("rightSphere"), MaterialClass::Glass);
  EXPECT_EQ(kind("light"), MaterialClass::Emissive);
  EXPECT_EQ(kind("floor"), MaterialClass::Diffuse);
  EXPECT_EQ(kind("leftWall"), MaterialClass::Diffuse);
  EXPECT_EQ(s.objects.size(), 8u);
  EXPECT_GT(s.triangle_count(), 2000u);
  EXPECT_NO_THROW(s.validate());
}

}  // namespace
}  // namespace wt
