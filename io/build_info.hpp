#pragma once
/// The program's version and the git commit it was configured from, for `--version` and the
/// provenance of every run folder. Defined in one generated file (build_info.cpp in the build
/// folder), so a new commit recompiles that file alone.
namespace marsadcs {
const char* program_version();  // e.g. "0.1.0"
const char* git_commit();       // 12 hex digits, or "unknown" outside a git checkout
}  // namespace marsadcs
