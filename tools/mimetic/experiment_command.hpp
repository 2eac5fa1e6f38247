#pragma once
#include <CLI/CLI.hpp>

namespace mimetic::cli {

/// `mimetic experiment high-five -o DIR [--offset X Y Z] [--speed S] [--no-reshape]`: the contact
/// experiment of sec. 6.4 with Figs. 10, 19, 21, 22 and 23 as PNG and CSV.
void addExperimentCommand(CLI::App& app);

}  // namespace mimetic::cli
