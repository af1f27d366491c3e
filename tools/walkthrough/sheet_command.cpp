#include "tools/walkthrough/sheet_command.hpp"

#include "engine/frame/display.hpp"
#include "engine/run/frame_selection.hpp"
#include "engine/run/run_fingerprint.hpp"
#include "engine/util/error.hpp"
#include "io/exr_io.hpp"
#include "io/output_pattern.hpp"
#include "io/png_io.hpp"
#include "tools/walkthrough/contact_sheet.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

namespace wt {

namespace fs = std::filesystem;

namespace {

struct SheetSettings {
  std::string frames;  // a folder, or an output pattern (out/%04d.png)
  std::string out;
  int every = 0;  // 0: so that at most kAutoThumbnails are shown
  int columns = 6, width = 160;
  double exposure = 0;  // EXR: 0 takes the run's exposure
};

constexpr int kAutoThumbnails = 48;

struct FrameFile {
  int number = 0;
  fs::path path;
  bool exr = false;
  std::map<std::string, std::string> text;  // the frame's metadata (render_run.cpp)
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// name = prefix digits .png|.exr: the frame number and the pattern it belongs to.
bool frame_name(const std::string& name, int* number, std::string* pattern) {
  const std::string ext = lower(fs::path(name).extension().string());
  if (ext != ".png" && ext != ".exr") return false;
  const std::string stem = fs::path(name).stem().string();
  std::size_t d = stem.size();
  while (d > 0 && std::isdigit(static_cast<unsigned char>(stem[d - 1]))) --d;
  if (d == stem.size() || stem.size() - d > 9) return false;
  *number = std::stoi(stem.substr(d));
  *pattern = stem.substr(0, d) + "#" + ext;
  return true;
}

// The frames of a folder (the pattern with most files, when it holds several) or of an
// output pattern, by number.
std::vector<FrameFile> find_frames(const std::string& where, const fs::path& out,
                                   int* ignored) {
  fs::path folder = where;
  std::string wanted;  // a pattern's "prefix#.ext"; empty: the folder's most common
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    if (where.find('%') == std::string::npos && where.find('#') == std::string::npos)
      throw Error("sheet: '" + where +
                  "' is not a folder of frames (nor a pattern such "
                  "as out/%04d.png)");
    const OutputPattern p(where);
    folder = fs::path(p.path(0)).parent_path();
    int n = 0;
    if (!frame_name(fs::path(p.path(0)).filename().string(), &n, &wanted))
      throw UsageError("sheet: '" + where + "': the frame number must end the file name");
    if (folder.empty()) folder = ".";
    if (!fs::is_directory(folder, ec))
      throw Error("sheet: the folder '" + folder.string() + "' does not exist");
  }
  std::map<std::string, std::vector<FrameFile>> by_pattern;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    if (!e.is_regular_file(ec)) continue;
    if (fs::equivalent(e.path(), out, ec)) continue;
    FrameFile f;
    std::string pattern;
    if (!frame_name(e.path().filename().string(), &f.number, &pattern)) continue;
    f.path = e.path();
    f.exr = lower(f.path.extension().string()) == ".exr";
    by_pattern[pattern].push_back(std::move(f));
  }
  if (ec) throw Error("sheet: cannot read the folder '" + folder.string() + "'");
  std::vector<FrameFile> frames;
  if (!wanted.empty()) {
    frames = std::move(by_pattern[wanted]);
  } else {
    for (auto& [pattern, files] : by_pattern)
      if (files.size() > frames.size()) frames = files;
  }
  std::size_t all = 0;
  for (const auto& [pattern, files] : by_pattern) all += files.size();
  *ignored = static_cast<int>(all - frames.size());
  std::sort(frames.begin(), frames.end(),
            [](const FrameFile& a, const FrameFile& b) { return a.number < b.number; });
  if (frames.empty())
    throw Error("sheet: no frames (name ending in a number, .png or .exr) in '" +
                folder.string() + "'");
  return frames;
}

std::string value(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? std::string() : it->second;
}

std::string percent(double share) {
  char s[32];
  std::snprintf(s, sizeof(s), share < 0.1 ? "%.1f%%" : "%.0f%%", 100 * share);
  return s;
}

int run_sheet(const SheetSettings& s) {
  const std::string ext = lower(fs::path(s.out).extension().string());
  if (ext != ".png")
    throw UsageError("sheet --out '" + s.out + "': the sheet is written as .png");
  int ignored = 0;
  std::vector<FrameFile> frames = find_frames(s.frames, s.out, &ignored);
  for (FrameFile& f : frames) {
    try {
      f.text = f.exr ? read_exr_text(f.path.string()) : read_png_text(f.path.string());
    } catch (const Error&) {
      // unreadable metadata: shown without a kind (the image read below says why)
    }
  }

  // The run: the fingerprint most frames carry.
  std::map<std::string, int> runs;
  for (const FrameFile& f : frames) ++runs[value(f.text, kFingerprintKey)];
  std::string run_hash;
  int run_count = 0;
  for (const auto& [hash, n] : runs)
    if (!hash.empty() && n > run_count) {
      run_hash = hash;
      run_count = n;
    }
  std::map<std::string, std::string> run;
  for (const FrameFile& f : frames)
    if (value(f.text, kFingerprintKey) == run_hash && !run_hash.empty()) {
      run = fingerprint_fields(value(f.text, kRunKey));
      break;
    }
  const std::string mode = value(run, "mode");
  double exposure = s.exposure;
  if (!(exposure > 0)) {
    const std::string viewing = value(run, "viewing");
    const std::size_t at = viewing.find("exposure ");
    exposure = at == std::string::npos ? 1.0 : std::atof(viewing.c_str() + at + 9);
    if (!(exposure > 0)) exposure = 1.0;
  }

  int keys = 0, derived = 0;
  double traced = 0;
  int with_share = 0;
  for (const FrameFile& f : frames) {
    const std::string kind = value(f.text, kKindKey);
    keys += kind == "key";
    derived += kind == "derived";
    const std::string t = value(f.text, kTracedKey);
    if (!t.empty()) {
      traced += std::atof(t.c_str());
      ++with_share;
    }
  }
  std::vector<int> missing;
  for (std::size_t i = 1; i < frames.size(); ++i)
    for (int n = frames[i - 1].number + 1; n < frames[i].number; ++n)
      missing.push_back(n);

  const int count = static_cast<int>(frames.size());
  const int span = frames.back().number - frames.front().number + 1;
  const int every =
      s.every > 0 ? s.every : std::max(1, (span + kAutoThumbnails - 1) / kAutoThumbnails);
  // Every Nth frame by number from the first; a missing one is a placeholder.
  std::map<int, const FrameFile*> by_number;
  for (const FrameFile& f : frames) by_number[f.number] = &f;
  std::vector<SheetThumbnail> thumbnails;
  int thumb_w = 0, thumb_h = 0;
  for (int n = frames.front().number; n <= frames.back().number; n += every) {
    const auto found = by_number.find(n);
    if (found == by_number.end()) {
      SheetThumbnail t;
      t.image =
          Plane<V3f>(std::max(1, thumb_w), std::max(1, thumb_h), V3f(0.1f, 0.0f, 0.0f));
      t.caption = std::to_string(n) + " missing";
      thumbnails.push_back(std::move(t));
      continue;
    }
    const FrameFile& f = *found->second;
    Plane<V3f> display;
    if (f.exr) {
      display = read_exr(f.path.string()).color;
      for (std::size_t k = 0; k < display.size(); ++k)
        for (int c = 0; c < 3; ++c)
          display[k][c] = display_value(display[k][c], static_cast<float>(exposure));
    } else {
      display = read_png(f.path.string());
    }
    SheetThumbnail t;
    t.image = thumbnail(display, s.width);
    thumb_w = t.image.width();
    thumb_h = t.image.height();
    const std::string kind = value(f.text, kKindKey);
    const std::string share = value(f.text, kTracedKey);
    t.caption = std::to_string(f.number);
    if (mode == "trace" || mode == "reference") {
      t.caption += " " + mode;
    } else if (kind == "key") {
      t.key = true;
      t.caption += " key";
    } else if (kind == "derived") {
      t.caption += " derived";
      if (!share.empty()) t.caption += " " + percent(std::atof(share.c_str()));
    }
    if (!run_hash.empty() && value(f.text, kFingerprintKey) != run_hash)
      t.caption += " other run";
    thumbnails.push_back(std::move(t));
  }

  std::vector<std::string> header;
  std::string first = "scene " + (value(run, "scene").empty() ? std::string("unknown")
                                                              : value(run, "scene"));
  if (!mode.empty()) first += "  mode " + mode;
  if (!value(run, "size").empty()) first += "  " + value(run, "size");
  header.push_back(first);
  std::string second = "frames " + std::to_string(frames.front().number) + "-" +
                       std::to_string(frames.back().number) + ": " +
                       std::to_string(count) + " on disk";
  if (mode == "hybrid" || mode == "fixed")
    second +=
        ", " + std::to_string(keys) + " key, " + std::to_string(derived) + " derived";
  if (with_share > 0) second += ", " + percent(traced / with_share) + " traced";
  second +=
      "; every " + std::to_string(every) + (every == 1 ? " frame" : " frames") + " shown";
  header.push_back(second);
  if (!missing.empty()) header.push_back("missing " + frames_text(missing));
  const int others = count - run_count;
  if (!run_hash.empty() && others > 0)
    header.push_back(std::to_string(others) + " of another run or none marked");

  SheetLayout layout;
  layout.columns = s.columns;
  const Plane<V3f> sheet = contact_sheet(header, thumbnails, layout);
  write_png(s.out, sheet);
  std::fprintf(stderr,
               "walkthrough: sheet: %zu of %d frames (every %d) from '%s' into '%s' "
               "(%dx%d)%s\n",
               thumbnails.size(), count, every, s.frames.c_str(), s.out.c_str(),
               sheet.width(), sheet.height(),
               ignored > 0 ? (", " + std::to_string(ignored) +
                              " files of another name pattern left out")
                                 .c_str()
                           : "");
  return 0;
}

}  // namespace

void add_sheet_command(CLI::App& app, int* status) {
  auto settings = std::make_shared<SheetSettings>();
  SheetSettings& s = *settings;
  CLI::App* cmd = app.add_subcommand(
      "sheet",
      "A contact sheet of rendered frames: every Nth as a thumbnail with its number and "
      "kind (keyframe, derived and its traced share)");
  cmd->add_option("frames", s.frames,
                  "the folder of frames, or their pattern (out/%04d.png)")
      ->required();
  cmd->add_option("-o,--out", s.out, "the sheet, .png")->required();
  cmd->add_option("--every", s.every, "every Nth frame (default: at most 48 thumbnails)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--columns", s.columns, "thumbnails per row")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_option("--width", s.width, "thumbnail width in pixels")
      ->capture_default_str()
      ->check(CLI::Range(8, 2048));
  cmd->add_option("--exposure", s.exposure,
                  "EXR frames: display exposure (default: the run's)")
      ->check(CLI::PositiveNumber);
  cmd->callback([settings, status] { *status = run_sheet(*settings); });
}

}  // namespace wt
