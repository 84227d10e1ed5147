#pragma once
/// Small file helpers shared by every stage: atomic writes, whole-file reads.
#include <functional>
#include <ostream>
#include <string>

namespace marsadcs {

/// Writes path through a temporary file beside it, renamed into place only when write returns
/// and the stream is good: a failure never leaves a half-written file. Throws InputError with
/// the path when the folder is not writable.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// The whole file as bytes; InputError naming the path when it cannot be read.
std::string read_file(const std::string& path, const char* what);

}  // namespace marsadcs
