#pragma once
/// Small file helpers shared by every stage: atomic writes, output-path checks, whole-file reads,
/// and the stop flag raised by SIGINT / SIGTERM that long writes and loops check.
#include <cstdint>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace marsadcs {

/// Thrown when SIGINT or SIGTERM arrived; signal is the signal number (exit 128 + signal).
struct Interrupted : std::runtime_error {
  explicit Interrupted(int sig);
  int signal;
};

/// Installs SIGINT / SIGTERM handlers that only raise the stop flag (no SA_RESTART), and a
/// watchdog thread: when a control-law plug-in call has not returned 0.8 s after the signal (or
/// the process has not ended after 10 s, whatever holds it), it ends the process at once with
/// 128 + signal, one line on stderr, the registered temporary outputs removed and the registered
/// child process groups killed (exit_now).
void install_stop_handlers();

/// Temporary outputs (files and folders) that exit_now removes when the process has to end at
/// once; forget one when it was renamed into place or removed.
void register_temporary(const std::string& path);
void forget_temporary(const std::string& path);
/// Child process groups (pool children) that exit_now kills first, before the temporaries go.
void register_child_group(int pgid);
void forget_child_group(int pgid);
/// Throws Interrupted when the stop flag is up.
void throw_if_stopped();
/// Raises the stop flag as SIGINT / SIGTERM do, from ordinary code and without the watchdog, for
/// a host that takes the signal itself (the Python module on KeyboardInterrupt); lower it once
/// the interrupted work has wound down.
void raise_stop_flag(int sig);
void lower_stop_flag();

/// A piece of a user's file for an error message: at most max_bytes of it, bytes outside
/// printable ASCII as \xHH (an invisible character shows where it is, an escape sequence never
/// reaches the terminal), "... (N bytes)" when cut; quoted_excerpt puts it in single quotes.
std::string excerpt(std::string_view text, std::size_t max_bytes = 80);
std::string quoted_excerpt(std::string_view text, std::size_t max_bytes = 80);

/// A word of a command line for /bin/sh to run: in single quotes, each ' as '\'' (every byte,
/// control characters included, reaches the program as it is).
std::string sh_quote(std::string_view word);
/// A word of a command line for a person to paste into bash (provenance, the pages' reproduce
/// commands): as it is when it holds only [A-Za-z0-9_./:=,+@%-] (and is not empty), in single
/// quotes when it holds no control character, else as $'...' with each byte outside printable
/// ASCII as \xHH and \ and ' escaped, so that the line shows every character and bash reads the
/// same bytes back (`bash -c 'printf %s WORD'` prints word).
std::string shell_word(std::string_view word);

using FileWriter = std::function<void(std::ostream&)>;

/// Writes path through a temporary file beside it (PATH.tmpPID), renamed into place only when
/// write returns and every byte reached the file: a failure never leaves a half-written file.
/// A file that cannot be created (missing or read-only folder) is an InputError naming the path;
/// a failed write (disk full, I/O error) or rename is a std::runtime_error (exit 1). The stop
/// flag is checked every 64 KiB: Interrupted, temporary file removed.
void write_atomically(const std::string& path, const FileWriter& write);

/// Several files as one: all are written to temporary files first and renamed into place only
/// when every one was written, so a failure leaves none of them.
void write_all_atomically(const std::vector<std::pair<std::string, FileWriter>>& files);

/// Checks, before any work, that path can be written as an output file: not empty, not an
/// existing folder or device, its folder exists, and it is not (and, for an input folder, not
/// inside) any of inputs. InputError naming option (e.g. "--out") and what to do otherwise.
void check_output_file(const std::string& path, const std::vector<std::string>& inputs,
                       const std::string& option);

/// True when path is other or lies inside the folder other (both resolved through symlinks;
/// false when either is empty).
bool same_or_inside(const std::string& path, const std::string& other);

/// Every occurrence of from in text replaced by to (e.g. a temporary path in a message by the
/// path the user gave).
std::string replace_all(std::string text, const std::string& from, const std::string& to);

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
