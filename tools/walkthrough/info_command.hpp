#pragma once
#include <CLI/CLI.hpp>

namespace wt {

// Adds `info`: what a render of the scene and path will do and skip, and its memory.
void add_info_command(CLI::App& app, int* status);

}  // namespace wt
