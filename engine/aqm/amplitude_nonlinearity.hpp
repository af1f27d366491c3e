#pragma once
// Daly's amplitude non-linearity for local adaptation: the eye's response compresses
// luminance, R(L) = L / (L + 12.6 L^0.63), scaled here by 100 (contrasts are ratios).
namespace wt {

inline constexpr double kNonlinearityScale = 100.0;

// R(L) for L in cd/m^2; R(0) = 0 (the formula is 0/0 there).
float amplitude_nonlinearity(float luminance);

// d ln R / d ln L at the level whose response is R: with R = 100 / (1 + 12.6 L^-0.37)
// this is 0.37 (1 - R / 100) (about 0.26 at 100 cd/m^2, 0.31 at 10).
double nonlinearity_log_slope(double response);

}  // namespace wt
