#pragma once
#include <CLI/CLI.hpp>

namespace wt {

// Adds `path`: writes the path a render would use (the scene's own, or the default one
// in free space) as a path file to edit.
void add_path_command(CLI::App& app, int* status);

}  // namespace wt
