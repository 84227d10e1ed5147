#pragma once
/// Helpers for the bad-input tests on top of cli_util.hpp: run marsadcs with a list of
/// arguments (each shell-quoted here) and list what a command left in a folder.
#include <filesystem>
#include <string>
#include <vector>

#include "cli_util.hpp"

namespace marsadcs::test {

using CliResult = CmdResult;

/// 'text' with embedded single quotes escaped, for /bin/sh.
inline std::string shell_quote(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// marsadcs args...; its stdout/stderr pass through files in log_dir (created).
inline CliResult run_marsadcs(const std::vector<std::string>& args,
                              const std::filesystem::path& log_dir) {
  std::filesystem::create_directories(log_dir);
  std::string line;
  for (const auto& a : args) line += shell_quote(a) + " ";
  return run_marsadcs(line, log_dir.string());
}

/// Files and folders left in dir (recursively), as paths relative to it.
inline std::vector<std::string> entries_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
    names.push_back(std::filesystem::relative(it->path(), dir).string());
  return names;
}

/// A fresh, empty folder under MARSADCS_TEST_OUT.
inline std::filesystem::path fresh_dir(const std::string& name) { return scratch_dir(name); }

}  // namespace marsadcs::test
