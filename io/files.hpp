#pragma once
/// Small file helpers shared by every stage: atomic writes, whole-file reads.
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

namespace marsadcs {

/// Writes path through a temporary file beside it, renamed into place only when write returns
/// and the stream is good: a failure never leaves a half-written file. Throws InputError with
/// the path when the folder is not writable.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Default bound of read_file: the small text files of a run (scenario, provenance, render
/// metadata, the report page) are kilobytes; 16 MiB leaves room and still refuses a stray disk
/// image.
inline constexpr std::uint64_t kMaxSmallFileBytes = 16ull << 20;

/// The whole file as bytes; InputError naming the path when it cannot be read, when it is not a
/// regular file (a folder, FIFO, device or socket is refused before it is opened for reading, so
/// nothing blocks or reads forever) or when it holds more than max_bytes.
std::string read_file(const std::string& path, const char* what,
                      std::uint64_t max_bytes = kMaxSmallFileBytes);

}  // namespace marsadcs
