#pragma once
// Crash-safe file replacement for every file the project writes (models, recordings, reports,
// the firmware's black box): after a crash, a full disk or a power loss at any moment the target
// holds either its old content or the complete new one, never a mix. Not real-time safe (file
// I/O and fsync): call from non-RT threads.

#include <cstddef>
#include <filesystem>
#include <string_view>

namespace mimetic {

/// Writes `bytes` to a temporary file in the same directory as `path` (a rename is only atomic
/// within one file system), fsyncs it, renames it over `path` and fsyncs the directory so the
/// rename itself is durable. The temporary is named ".<file name>.mimetic-tmp.<pid>.<n>" and
/// removed on failure; a crash leaves it behind for removeStaleTemporaries(). Throws
/// std::system_error (a std::runtime_error) whose what() names `path`, the failing step and the
/// errno text.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// True for a file name writeFileAtomically() uses for its temporaries.
bool isAtomicWriteTemporary(const std::filesystem::path& fileName);

/// Deletes the temporaries in `directory` left by processes that no longer exist (those of
/// live processes, this one included, may be mid-write and are kept). Returns how many were
/// deleted. Throws std::filesystem::filesystem_error if the directory cannot be read.
std::size_t removeStaleTemporaries(const std::filesystem::path& directory);

namespace testing {
/// Called after each chunk written to the temporary file with the bytes written so far and the
/// total; lets a test kill the process mid-write. Process-wide; nullptr (default): none.
using AtomicWriteHook = void (*)(std::size_t written, std::size_t total) noexcept;
void setAtomicWriteHook(AtomicWriteHook hook) noexcept;
}  // namespace testing

}  // namespace mimetic
