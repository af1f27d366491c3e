#pragma once
// The AQM's probability map as a picture a reader can read: false colour over the
// reference's grey, and below it a colour bar with the probabilities 0, 0.5, 0.75 (1 JND),
// 0.95 and 1 marked and labelled.
#include <string>

#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

namespace wt {

// Rows the legend adds below the map (it scales with the width).
int heat_map_legend_rows(int width);
// The map with its legend: width x (height + heat_map_legend_rows(width)), display values.
Plane<V3f> heat_map(const Plane<V3f>& reference, const Plane<float>& probability,
                    float exposure);
// The colour of probability p on the map's ramp (blue, cyan, green, yellow, red).
V3f heat_colour(float p);

}  // namespace wt
