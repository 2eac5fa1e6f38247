#pragma once
// Files the project writes (models, recordings, reports) are written atomically: a crash or a
// full disk mid-write never leaves a half file where a good one was. The content goes to a temp
// file in the same folder (so the rename stays on one file system), is fsynced, then renamed
// over the target. Not real-time safe (file I/O).
#include <string>

namespace mimetic {

/// Writes `content` to `path` atomically; on any failure the previous file at `path` (if any) is
/// left untouched and the temp file removed. Throws std::runtime_error naming the path and the
/// system error.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace mimetic
