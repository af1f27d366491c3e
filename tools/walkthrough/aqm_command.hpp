#pragma once
#include <CLI/CLI.hpp>

namespace wt {

// Adds `aqm REF TEST`: the Animation Quality Metric of two frames as a map and figures.
void add_aqm_command(CLI::App& app, int* status);

}  // namespace wt
