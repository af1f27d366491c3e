#pragma once
#include <CLI/CLI.hpp>

namespace wt {

// Adds `sheet`: a contact sheet of a folder of frames (contact_sheet.hpp).
void add_sheet_command(CLI::App& app, int* status);

}  // namespace wt
