#pragma once
// How the animation is watched: the numbers that turn pixels into degrees, pixel flow
// into deg/s and rendered radiance into cd/m^2. Mistaking them is the commonest misuse of
// such metrics, so every default is printed by describe().
#include <string>
#include <string_view>

namespace wt {

// Which retinal velocity the CSF is read at (paper, section 5.2): the eye tracks the
// motion (smooth pursuit), does not track it, or the more sensitive of the two per
// channel.
enum class Tracking { Pursuit, None, Conservative };

const char* to_string(Tracking t);  // "pursuit", "none", "conservative"
// Throws wt::Error naming the accepted words.
Tracking parse_tracking(std::string_view word);

struct ViewingConditions {
  double ppd = 30;              // pixels per degree of visual angle
  double fps = 30;              // playback rate: flow in px/frame -> deg/s
  double peak_luminance = 100;  // cd/m^2 of display value 1 (the Daly CSF's fitted level)
  double black_level = 0.1;     // cd/m^2 at display value 0 (a 1000:1 LCD)
  double ambient_lux = 100;     // light falling on the screen (a dim living room)
  double exposure = 1;          // display value = clamp(exposure x linear RGB, 0, 1)
  Tracking tracking = Tracking::Pursuit;
};

// "ppd 30, fps 30, peak 100 cd/m^2, black 0.1 cd/m^2, ambient 100 lux, exposure 1,
// tracking pursuit".
std::string describe(const ViewingConditions& v);
// Throws wt::Error unless ppd, fps and peak are finite and > 0, exposure and ambient
// finite >= 0 and the black level finite, >= 0 and below the peak.
void validate(const ViewingConditions& v);

}  // namespace wt
