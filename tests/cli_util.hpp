#pragma once
// Runs the built marsadcs binary for CLI tests: exit code, stdout and stderr.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "test_paths.hpp"

namespace marsadcs::test {

struct CmdResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// A fresh empty scratch folder under the build tree for one test.
inline std::string scratch_dir(const std::string& name) {
  const std::string dir = std::string(MARSADCS_TEST_OUT) + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Runs `PREFIX BINARY ARGS` in /bin/sh (PREFIX e.g. "PATH=/x" or "ulimit -f 20; exec";
/// ARGS already shell-quoted by the caller), capturing both streams.
inline CmdResult run_binary_with(const std::string& binary, const std::string& prefix, const std::string& args,
                                 const std::string& scratch) {
  const std::string out = scratch + "/.stdout", err = scratch + "/.stderr";
  const std::string cmd = prefix + " '" + binary + "' " + args + " >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  CmdResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// Runs `PREFIX marsadcs ARGS` (see run_binary_with).
inline CmdResult run_marsadcs_with(const std::string& prefix, const std::string& args, const std::string& scratch) {
  return run_binary_with(MARSADCS_BIN, prefix, args, scratch);
}

/// Runs `marsadcs ARGS` (ARGS already shell-quoted by the caller), capturing both streams.
inline CmdResult run_marsadcs(const std::string& args, const std::string& scratch) {
  return run_marsadcs_with("", args, scratch);
}

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// Whether text holds what.
inline bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

/// How often what occurs in text, overlapping occurrences included.
inline int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// Writes text to the file p (binary), creating its folder.
inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

/// Folders named TARGET.tmp* beside target (the temporary folders of a run into target).
inline std::vector<std::filesystem::path> temp_folders_beside(const std::filesystem::path& target) {
  std::vector<std::filesystem::path> found;
  const std::string prefix = target.filename().string() + ".tmp";
  for (auto& e : std::filesystem::directory_iterator(target.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) found.push_back(e.path());
  return found;
}

/// The path of the test plug-in tests/plugins/faulty.c built for FAULT (e.g. "hang").
inline std::string faulty_plugin(const std::string& fault) {
  return std::string(MARSADCS_TEST_PLUGINS_DIR) + "/faulty_" + fault + ".so";
}

}  // namespace marsadcs::test
