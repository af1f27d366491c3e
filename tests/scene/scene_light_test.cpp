// --light: a scene whose own emitters are dim or missing gets the default ceiling lights
// (auto), and each explicit choice does what it says. Powers against their closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/scene/scene_light.hpp"
#include "engine/util/error.hpp"

namespace wt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 10 x 3 x 10 m room (its floor and a far corner set the bounds) with one emitter: a
// 1 x 1 m quad under the ceiling of radiance `ke` (luminance ke).
Scene room_with_lamp(float ke) {
  Scene s;
  s.name = "room";
  Material wall;
  wall.diffuse = V3f(0.5f);
  s.materials.push_back(wall);
  Mesh floor;
  floor.name = "floor";
  floor.positions = {{0, 0, 0}, {10, 0, 0}, {10, 0, 10}, {0, 0, 10}, {0, 3, 0}};
  floor.indices = {0, 2, 1, 0, 3, 2};
  s.objects.push_back(floor);
  Material lamp;
  lamp.kind = MaterialClass::Emissive;
  lamp.emission = V3f(ke);
  s.materials.push_back(lamp);
  Mesh quad;
  quad.name = "lamp";
  quad.material = 1;
  quad.positions = {{4, 2.9f, 4}, {5, 2.9f, 4}, {5, 2.9f, 5}, {4, 2.9f, 5}};
  quad.indices = {0, 1, 2, 0, 2, 3};
  s.objects.push_back(quad);
  return s;
}

int emissive_objects(const Scene& s) {
  int n = 0;
  for (const Mesh& m : s.objects)
    n += s.materials[m.material].kind == MaterialClass::Emissive ? 1 : 0;
  return n;
}

TEST(SceneLight, PowersAreTheirClosedForms) {
  // A Lambertian emitter of radiance L and area A emits pi L A from its lit face.
  EXPECT_NEAR(emitted_power(room_with_lamp(2.0f)), kPi * 2.0 * 1.0, 1e-4);
  Scene two = room_with_lamp(2.0f);
  two.materials[1].two_sided = true;
  EXPECT_NEAR(emitted_power(two), 2 * kPi * 2.0, 1e-4);
  // An isotropic point light of intensity I emits 4 pi I.
  Scene point = room_with_lamp(0.0f);
  point.point_lights.push_back({V3f(1, 1, 1), V3f(3.0f)});
  EXPECT_NEAR(emitted_power(point), 4 * kPi * 3.0, 1e-4);
  // The default panels aim at about 4 W/m^2 from a ceiling h above the floor: two panels
  // of radiance 4 h^2 / (2 A) and area A each emit 4 pi h^2 together (h = 0.98 x 3 m).
  const double h = 0.98 * 3.0;
  EXPECT_NEAR(default_light_power(room_with_lamp(1).bounds()), 4 * kPi * h * h, 1e-2);
}

TEST(SceneLight, AutoAddsTheDefaultLightsOnlyWhenTheScenesOwnAreDim) {
  // Ke 0.3 on 1 m^2 (the lava of the issue): 0.94 W against the panels' 108.6 W.
  Scene dim = room_with_lamp(0.3f);
  const LightChoice d = apply_scene_light(dim, SceneLight::Auto);
  EXPECT_LT(d.power_share, kDimLightShare);
  EXPECT_TRUE(d.default_added);
  EXPECT_EQ(emissive_objects(dim), 2) << "the lamp stays, the panels are added";
  EXPECT_NE(d.note.find("dim"), std::string::npos) << d.note;
  // Ke 50: 157 W, more than the panels: left as it is, nothing said.
  Scene bright = room_with_lamp(50.0f);
  const LightChoice b = apply_scene_light(bright, SceneLight::Auto);
  EXPECT_GT(b.power_share, 1.0);
  EXPECT_FALSE(b.default_added);
  EXPECT_EQ(bright.objects.size(), 2u);
  EXPECT_TRUE(b.note.empty()) << b.note;
  // No light at all: the panels, whatever the choice but default's own.
  Scene dark = room_with_lamp(0.0f);
  dark.objects.pop_back();
  EXPECT_TRUE(apply_scene_light(dark, SceneLight::Scene).default_added);
}

TEST(SceneLight, ExplicitChoicesDoWhatTheySay) {
  Scene own = room_with_lamp(0.3f);
  EXPECT_FALSE(apply_scene_light(own, SceneLight::Scene).default_added);
  EXPECT_EQ(emissive_objects(own), 1) << "--light scene keeps a dim scene dim";
  Scene both = room_with_lamp(50.0f);
  EXPECT_TRUE(apply_scene_light(both, SceneLight::Both).default_added);
  EXPECT_EQ(emissive_objects(both), 2);
  Scene panels_only = room_with_lamp(50.0f);
  const LightChoice p = apply_scene_light(panels_only, SceneLight::Default);
  EXPECT_TRUE(p.scene_emitters_off);
  EXPECT_EQ(emissive_objects(panels_only), 1) << "only the panels emit";
  EXPECT_EQ(panels_only.materials[1].emission, V3f(0.0f)) << "the lamp is a surface";
  EXPECT_EQ(panels_only.objects.back().name, "default ceiling lights");
}

TEST(SceneLight, ParsesTheOptionAndRefusesAnythingElse) {
  for (const SceneLight l :
       {SceneLight::Auto, SceneLight::Scene, SceneLight::Default, SceneLight::Both})
    EXPECT_EQ(parse_scene_light(to_string(l)), l);
  EXPECT_THROW(parse_scene_light("on"), UsageError);
  EXPECT_THROW(parse_scene_light(""), UsageError);
}

}  // namespace
}  // namespace wt
