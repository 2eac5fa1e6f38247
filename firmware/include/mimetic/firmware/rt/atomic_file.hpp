#pragma once
// Crash-safe file replacement for the black box and other files the firmware writes. The one
// implementation lives in mimetic::learning (the lower layer, shared with the model files and
// the tools); this header keeps the firmware's names. Not real-time safe: call from non-RT
// threads.

#include "mimetic/learning/io/atomic_file.hpp"

namespace mimetic::firmware::rt {

using mimetic::isAtomicWriteTemporary;
using mimetic::removeStaleTemporaries;
using mimetic::writeFileAtomically;

namespace testing {
using mimetic::testing::AtomicWriteHook;
using mimetic::testing::setAtomicWriteHook;
}  // namespace testing

}  // namespace mimetic::firmware::rt
