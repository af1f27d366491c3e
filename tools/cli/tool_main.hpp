#pragma once
// The command-line contract every program under tools/ keeps: CLI11 parses (--help,
// typed values, ranges), one error prefix ("NAME: error: ..."), and the exit statuses of
// the README: 0 success, 1 a refused input or a failed run (wt::Error), 2 an option
// wrong by itself (CLI11's refusals and wt::UsageError).
#include <CLI/CLI.hpp>

#include <functional>

namespace wt {

// Parses argv into app, then runs body (which may be empty when the app's callbacks do
// the work) and returns its status, or the status of the error it throws.
int run_tool(CLI::App& app, int argc, char** argv, const std::function<int()>& body = {});

}  // namespace wt
