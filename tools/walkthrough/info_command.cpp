#include "tools/walkthrough/info_command.hpp"

#include "budgets/byte_size.hpp"
#include "budgets/memory_plan.hpp"
#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/filter/motion_compensated_filter.hpp"
#include "engine/plan/key_spacing.hpp"
#include "engine/run/run_memory.hpp"
#include "engine/texture/retexture.hpp"
#include "engine/trace/tracer.hpp"
#include "io/scene_source.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/walkthrough/scene_file_options.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

namespace wt {

namespace {
struct InfoSettings {
  std::string scene = "atrium", path_file, size = "640x480";
  SceneFileArgs file;
  int length = 0, repeat = 1, key_every = 25;
  std::string memory = kDefaultMemory;
};

int run_info(const InfoSettings& s) {
  const ImageSize size = parse_size(s.size);
  const SceneSource src = load_scene(s.scene, obj_options(s.file), s.path_file);
  const Walkthrough walk(src.path, s.length, s.repeat);
  const Scene& scene = src.scene;

  std::size_t by_class[5] = {};
  for (const Mesh& m : scene.objects)
    by_class[static_cast<int>(scene.materials[m.material].kind)] += m.triangle_count();
  const Imath::Box3f b = scene.bounds();
  std::printf("scene '%s': %zu triangles in %zu objects, bounds %.2f x %.2f x %.2f m\n",
              scene.name.c_str(), scene.triangle_count(), scene.objects.size(),
              b.size().x, b.size().y, b.size().z);
  std::printf(
      "  triangles by class: diffuse %zu, glossy %zu, mirror %zu, glass %zu, emissive "
      "%zu; %zu point lights\n",
      by_class[0], by_class[1], by_class[2], by_class[3], by_class[4],
      scene.point_lights.size());
  std::printf(
      "  light: the scene's own emitters give %.3g %% of the default ceiling "
      "lights' power (dim below %.0f %%)%s%s\n",
      100 * src.light.power_share, 100 * kDimLightShare,
      src.light.note.empty() ? "" : "; ", src.light.note.c_str());

  // The path: length and the frames where the camera rests.
  double length = 0;
  int resting = 0;
  for (int f = 1; f < walk.frame_count(); ++f) {
    const Camera a = walk.camera(f - 1, size.width, size.height),
                 c = walk.camera(f, size.width, size.height);
    length += (c.eye - a.eye).length();
    resting += same_pose(a, c) ? 1 : 0;
  }
  std::printf(
      "walkthrough: %d frames at %.3g fps (%.1f s), camera travels %.1f m, at rest for "
      "%d frame steps\n",
      walk.frame_count(), walk.path().fps(), walk.frame_count() / walk.path().fps(),
      length, resting);

  const KeySpacing spacing(walk.frame_count(), s.key_every);
  const bool view_dependent = scene.has_view_dependent_materials();
  std::printf(
      "hybrid: %zu initial keyframes (every %d frames and the last); the metric runs "
      "once per segment, more where it splits\n",
      spacing.keyframes().size(), s.key_every);
  std::printf("  specular analysis and re-tracing: %s\n",
              view_dependent ? "yes (the scene has glossy, mirror or glass objects; "
                               "skipped per segment when none is in view)"
                             : "skipped: no view-dependent material in the scene");
  std::printf("  secondary rays beyond shadows: %s\n",
              view_dependent ? "for mirror and glass pixels" : "none");
  std::size_t retextured = 0;
  for (const Mesh& mesh : scene.objects)
    retextured += is_retextured(scene.materials[mesh.material]) ? 1 : 0;
  if (retextured > 0)
    std::printf(
        "  warps re-texture %zu object%s with a pattern (only their shading is warped)\n",
        retextured, retextured == 1 ? "" : "s");
  else
    std::printf("  warps carry colour as it is: no patterned diffuse surface\n");
  if (resting > 0)
    std::printf(
        "  segments where the camera rests reuse their keyframe: no warp, no metric\n");
  if (!scene.texture_files.empty()) {
    std::size_t textured = 0;
    for (const Mesh& mesh : scene.objects)
      textured +=
          scene.materials[mesh.material].diffuse_map >= 0 && !mesh.texcoords.empty();
    std::printf(
        "textures: %zu map_Kd image%s on %zu object%s (filtered over each sample's "
        "footprint; derived frames re-texture them, a primary ray a pixel)\n",
        scene.texture_files.size(), scene.texture_files.size() == 1 ? "" : "s", textured,
        textured == 1 ? "" : "s");
  }

  // Memory: the plan `render` enforces, for each mode, with PNG output and the filter on.
  std::printf(
      "memory at %dx%d (the plan render --memory checks before any work; PNG output, "
      "filter on):\n",
      size.width, size.height);
  const std::int64_t budget = parse_byte_size(s.memory, "--memory");
  for (RenderMode mode : {RenderMode::Hybrid, RenderMode::Fixed, RenderMode::Trace,
                          RenderMode::Reference}) {
    RenderShapeInputs in;
    in.mode = mode;
    in.width = size.width;
    in.height = size.height;
    in.antialiasing = Antialiasing::Coverage;  // render's default
    in.key_every = s.key_every;
    in.png = true;
    in.scene = &scene;
    in.lighting_bytes = static_cast<std::int64_t>(
        Tracer::lighting_bytes_upper_bound(scene, TraceOptions{}));
    in.lighting_setup_bytes = static_cast<std::int64_t>(
        Tracer::lighting_setup_bytes_upper_bound(scene, TraceOptions{}));
    TraceOptions topt;
    topt.texture_cache_bytes = static_cast<std::size_t>(texture_cache_bytes(budget));
    in.texture_bytes = texture_plan_bytes(scene, topt);
    const RunShape shape = render_shape(in);
    const MemoryPlan least = minimum_memory(shape);
    const MemoryPlan plan = plan_memory(shape, budget);
    std::printf("  %-9s %s minimum%s\n", mode_name(mode),
                format_bytes(least.total()).c_str(),
                least.total() > budget ? " (above --memory: refused)" : "");
    if (plan.keyframes_held < plan.keyframes_wanted && least.total() <= budget)
      std::printf(
          "            --memory holds %d of the %d keyframes the recursion may "
          "need (%s holds them all)\n",
          plan.keyframes_held, plan.keyframes_wanted,
          format_bytes(plan_memory(shape).total()).c_str());
    if (mode == RenderMode::Hybrid)  // (the minimum where even that is refused)
      std::printf("%s\n", plan.describe().c_str());
  }
  return 0;
}
}  // namespace

void add_info_command(CLI::App& app, int* status) {
  auto settings = std::make_shared<InfoSettings>();
  InfoSettings& s = *settings;
  CLI::App* cmd = app.add_subcommand(
      "info", "What a render will do and skip, and the memory it needs");
  cmd->add_option("--scene", s.scene, "atrium, cornell, or an OBJ file")
      ->capture_default_str();
  add_scene_file_options(cmd, s.file);
  cmd->add_option("--path", s.path_file, "camera path (JSON)");
  cmd->add_option("--length", s.length, "resample the path to N frames")
      ->check(CLI::Range(2, 100000000));
  cmd->add_option("--repeat", s.repeat, "play the path K times, forth and back")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--size", s.size, "image size WxH")->capture_default_str();
  cmd->add_option("--key-every", s.key_every, "initial keyframe spacing")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--memory", s.memory, "the budget to check the plans against")
      ->capture_default_str();
  cmd->callback([settings, status] { *status = run_info(*settings); });
}

}  // namespace wt
