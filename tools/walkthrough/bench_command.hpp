#pragma once
#include <CLI/CLI.hpp>

namespace wt {

// Adds `bench`: the same walkthrough in every mode, each as a child `render`, and a
// table of run time against error (bench.csv, bench.md, bench.png).
void add_bench_command(CLI::App& app, int* status);

}  // namespace wt
