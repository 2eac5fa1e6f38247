#pragma once
#include <CLI/CLI.hpp>

namespace mimetic::cli {

/// `mimetic train motion --name NAME [--states N --topology T --covariance C --iterations I]
/// CLIP... -o DIR`: Baum-Welch on the clips' motion features, saved as DIR/NAME.yaml.
void addTrainCommand(CLI::App& app);

}  // namespace mimetic::cli
