#include "io/path_reader.hpp"
#include "io/path_writer.hpp"

#include "engine/util/error.hpp"

#include <gtest/gtest.h>

#include "tests/temp_dir.hpp"

#include <unistd.h>
#include <filesystem>
#include <fstream>

namespace wt {
namespace {

namespace fs = std::filesystem;
using Imath::V3d;

class PathReader : public wt::testing::TempDirTest {
 protected:
  // The message of read_path's wt::Error for `text`, checked to name the file.
  std::string error_for(const std::string& text) {
    const std::string file = write("bad-path.json", text);
    try {
      read_path(file);
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file), std::string::npos) << msg;
      return msg;
    }
    ADD_FAILURE() << "no error for: " << text;
    return "";
  }
};

const char* const kTwoKeys = R"({"fps": 24, "keys": [
  {"frame": 0,  "eye": [0, 1.6, 0], "target": [0, 1.6, 1], "up": [0, 2, 0], "fov": 50},
  {"frame": 60, "eye": [2, 1.6, 5], "target": [3, 1.5, 6]}]})";

// `walkthrough path` writes what the reader reads: the same keys, poses and rate.
TEST_F(PathReader, AWrittenPathReadsBackAsTheSamePath) {
  std::vector<PathKey> keys(3);
  for (int k = 0; k < 3; ++k) {
    keys[static_cast<std::size_t>(k)].frame = 10.0 * k;
    keys[static_cast<std::size_t>(k)].eye = Imath::V3d(0.1 * k, 1.6, -0.3 * k);
    keys[static_cast<std::size_t>(k)].target = Imath::V3d(1.0 / 3.0, 1.5, 2.0 + k);
    keys[static_cast<std::size_t>(k)].fov = 50.0 + k;
  }
  const CameraPath path(keys, 24.0, "test");
  write_path(file("p.json"), path);
  const CameraPath back = read_path(file("p.json"));
  EXPECT_EQ(back.fps(), 24.0);
  ASSERT_EQ(back.keys().size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back.keys()[k].frame, path.keys()[k].frame);
    EXPECT_EQ(back.keys()[k].eye, path.keys()[k].eye) << "doubles written exactly";
    EXPECT_EQ(back.keys()[k].target, path.keys()[k].target);
    EXPECT_EQ(back.keys()[k].up, path.keys()[k].up);
    EXPECT_EQ(back.keys()[k].fov, path.keys()[k].fov);
  }
  EXPECT_THROW(write_path(file("no/such/folder/p.json"), path), Error);
}

TEST_F(PathReader, ReadsKeysAndDefaultsUpAndFov) {
  const CameraPath path = read_path(write("walk.json", kTwoKeys));
  EXPECT_EQ(path.fps(), 24);
  ASSERT_EQ(path.keys().size(), 2u);
  const PathKey& a = path.keys()[0];
  const PathKey& b = path.keys()[1];
  EXPECT_EQ(a.frame, 0);
  EXPECT_EQ(a.eye, V3d(0, 1.6, 0));
  EXPECT_EQ(a.target, V3d(0, 1.6, 1));
  EXPECT_EQ(a.up, V3d(0, 2, 0));
  EXPECT_EQ(a.fov, 50);
  EXPECT_EQ(b.frame, 60);
  EXPECT_EQ(b.up, V3d(0, 1, 0));
  EXPECT_EQ(b.fov, 60);
  EXPECT_EQ(path.frame_count(), 61);
}

TEST_F(PathReader, TimeKeysAreSecondsAtTheFileFps) {
  const CameraPath path = parse_path(R"({"fps": 25, "keys": [
      {"time": 0, "eye": [0, 0, 0], "target": [0, 0, -1]},
      {"time": 1.5, "eye": [1, 0, 0], "target": [1, 0, -1]},
      {"frame": 50, "eye": [2, 0, 0], "target": [2, 0, -1]}]})",
                                     "inline");
  EXPECT_EQ(path.keys()[1].frame, 37.5);
  EXPECT_EQ(path.keys()[2].frame, 50);
}

TEST_F(PathReader, FpsDefaultsTo30) {
  const CameraPath path = parse_path(R"({"keys": [
      {"time": 0, "eye": [0, 0, 0], "target": [0, 0, -1]},
      {"time": 2, "eye": [1, 0, 0], "target": [1, 0, -1]}]})",
                                     "inline");
  EXPECT_EQ(path.fps(), 30);
  EXPECT_EQ(path.keys()[1].frame, 60);
}

TEST_F(PathReader, MissingFileIsNamed) {
  const std::string file = (dir_ / "nowhere.json").string();
  try {
    read_path(file);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.json"), std::string::npos);
  }
}

TEST_F(PathReader, MalformedJsonNamesItsLine) {
  const std::string msg = error_for("{\"keys\": [\n  {\"frame\": 0,,}\n]}");
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
}

TEST_F(PathReader, NumberOverflowIsRefusedWithItsLine) {
  const std::string msg = error_for(R"({"keys": [
      {"frame": 0, "eye": [1e400, 0, 0], "target": [0, 0, -1]},
      {"frame": 9, "eye": [1, 0, 0], "target": [1, 0, -1]}]})");
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
}

const char* const kSecond = R"({"frame": 9, "eye": [1, 0, 0], "target": [1, 0, -1]})";

// A file whose key 1 is `key`, key 0 valid.
std::string with_key(const std::string& key) {
  return std::string(R"({"keys": [)") + kSecond + ", " + key + "]}";
}

TEST_F(PathReader, RefusesBadStructure) {
  EXPECT_NE(error_for("[1, 2]").find("JSON object"), std::string::npos);
  EXPECT_NE(error_for(R"({"fps": 30})").find("'keys'"), std::string::npos);
  EXPECT_NE(error_for(R"({"keys": {}})").find("'keys'"), std::string::npos);
  EXPECT_NE(error_for(R"({"keys": [], "name": "x"})").find("unknown field 'name'"),
            std::string::npos);
  EXPECT_NE(error_for(with_key("7")).find("key 1: must be an object"), std::string::npos);
  EXPECT_NE(
      error_for(R"({"keys": [)" + std::string(kSecond) + "]}").find("at least 2 keys"),
      std::string::npos);
}

TEST_F(PathReader, RefusesBadFieldsNamingTheKey) {
  struct Case {
    std::string key, expect;
  };
  const std::vector<Case> cases = {
      {R"({"eye": [0, 0, 0], "target": [0, 0, 1]})",
       "key 1: give exactly one of 'frame' and 'time'"},
      {R"({"frame": 1, "time": 1, "eye": [0, 0, 0], "target": [0, 0, 1]})",
       "key 1: give exactly one"},
      {R"({"frame": "20", "eye": [0, 0, 0], "target": [0, 0, 1]})",
       "key 1: 'frame' must be a number"},
      {R"({"frame": true, "eye": [0, 0, 0], "target": [0, 0, 1]})",
       "key 1: 'frame' must be a number"},
      {R"({"frame": 20, "target": [0, 0, 1]})", "key 1: missing 'eye'"},
      {R"({"frame": 20, "eye": [0, 0, 0]})", "key 1: missing 'target'"},
      {R"({"frame": 20, "eye": [0, 0], "target": [0, 0, 1]})",
       "key 1: 'eye' must be an array of 3 numbers"},
      {R"({"frame": 20, "eye": [0, 0, 0, 0], "target": [0, 0, 1]})",
       "key 1: 'eye' must be an array"},
      {R"({"frame": 20, "eye": [0, "a", 0], "target": [0, 0, 1]})",
       "key 1: 'eye' must be a number"},
      {R"({"frame": 20, "eye": [0, 0, 0], "target": 5})",
       "key 1: 'target' must be an array"},
      {R"({"frame": 20, "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1]})",
       "key 1: 'up' must be an array"},
      {R"({"frame": 20, "eye": [0, 0, 0], "target": [0, 0, 1], "fov": null})",
       "key 1: 'fov' must be a number"},
      {R"({"frame": 20, "eye": [0, 0, 0], "target": [0, 0, 1], "fov": 180})",
       "key 1: fov 180 is outside"},
      {R"({"frame": 20, "eye": [0, 0, 0], "target": [0, 0, 1], "fvo": 50})",
       "key 1: unknown field 'fvo'"},
      {R"({"frame": 20, "eye": [0, 0, 1], "target": [0, 0, 1]})",
       "key 1: eye and target coincide"},
      {R"({"frame": 3, "eye": [0, 0, 0], "target": [0, 0, 1]})",
       "key 1: frame 3 comes before"},
      {R"({"time": -1, "eye": [0, 0, 0], "target": [0, 0, 1]})", "negative"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_for(with_key(c.key));
    EXPECT_NE(msg.find(c.expect), std::string::npos)
        << "got '" << msg << "', expected '" << c.expect << "'";
  }
}

TEST_F(PathReader, RefusesBadFps) {
  const std::string keys =
      std::string(R"("keys": [{"frame": 0, "eye": [0, 0, 0], "target": [0, 0, 1]}, )") +
      kSecond + "]";
  EXPECT_NE(error_for("{\"fps\": 0, " + keys + "}").find("'fps' must be > 0"),
            std::string::npos);
  EXPECT_NE(error_for("{\"fps\": -24, " + keys + "}").find("'fps' must be > 0"),
            std::string::npos);
  EXPECT_NE(error_for("{\"fps\": \"30\", " + keys + "}").find("'fps' must be a number"),
            std::string::npos);
}

TEST_F(PathReader, RefusesDuplicateFrames) {
  const std::string msg =
      error_for(R"({"keys": [{"frame": 0, "eye": [0, 0, 0], "target": [0, 0, 1]}, )" +
                std::string(kSecond) + ", " + kSecond + "]}");
  EXPECT_NE(msg.find("key 2: duplicate key frame 9"), std::string::npos) << msg;
}

TEST_F(PathReader, RefusesAZeroLengthPath) {
  const std::string msg =
      error_for(R"({"keys": [{"frame": 9, "eye": [0, 0, 0], "target": [0, 0, 1]}, )" +
                std::string(kSecond) + "]}");
  EXPECT_NE(msg.find("zero-length"), std::string::npos) << msg;
}

}  // namespace
}  // namespace wt
