#pragma once
#include <CLI/CLI.hpp>

namespace mimetic::cli {

/// `mimetic generate --model M.yaml -o OUT.c3d|OUT.csv [--method expected|montecarlo]
/// [--samples N] [--frames F] [--seed S]`: a performance of a motion primitive as markers.
void addGenerateCommand(CLI::App& app);

}  // namespace mimetic::cli
