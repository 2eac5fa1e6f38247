#pragma once
// The tools write their files atomically with the project's helper (it moved to
// mimetic::learning so the model files and the tools share one implementation).
#include "mimetic/learning/io/atomic_file.hpp"

namespace mimetic::cli {

using mimetic::writeFileAtomically;

}  // namespace mimetic::cli
