#pragma once
// Opens a page in headless Chromium through tests/browser/check_page.mjs (Node, Chrome DevTools
// Protocol over a pipe, no npm packages), for the [browser] tests.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/wait.h>

#include "cli_util.hpp"

namespace marsadcs::test {

struct PageCheck {
  int exit_code = -1;     // check_page.mjs: 0 all checks pass, 1 one fails, 2 cannot drive the browser
  std::string json, err;  // its one JSON line of findings, its stderr
};

/// Fails the test (never passes silently) when node or /usr/bin/chromium is missing; otherwise
/// runs check_page.mjs on page with the screenshot at shot and extra_args (already shell-quoted),
/// its output kept in scratch.
inline PageCheck check_page(const std::string& page, const std::string& shot, const std::string& extra_args,
                            const std::string& scratch) {
  if (std::system("command -v node >/dev/null 2>&1") != 0)
    FAIL("node not found: install Debian's nodejs (scripts/setup.sh) to run the [browser] test");
  if (!std::filesystem::exists("/usr/bin/chromium"))
    FAIL("/usr/bin/chromium not found: install Debian's chromium (scripts/setup.sh)");
  // Appended piece by piece: one long + chain trips GCC 12's -Warray-bounds false positive.
  std::string cmd = "node '";
  cmd += MARSADCS_SOURCE_DIR;
  cmd += "/tests/browser/check_page.mjs' '" + page + "' '" + shot + "' " + extra_args;
  cmd += " >'" + scratch + "/check.json' 2>'" + scratch + "/check.err'";
  const int status = std::system(cmd.c_str());
  PageCheck r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.json = slurp(scratch + "/check.json");
  r.err = slurp(scratch + "/check.err");
  return r;
}

}  // namespace marsadcs::test
