#pragma once
#include <CLI/CLI.hpp>

namespace mimetic::cli {

/// `mimetic recognize --models DIR CLIP... [--missing F --seed S]`: log P(O|λ) of every clip
/// under every motion primitive, laid out like the paper's Table 1, and the argmax per clip.
void addRecognizeCommand(CLI::App& app);

}  // namespace mimetic::cli
