#pragma once
/// MARSADCS_DEMAND(cond, message): an internal invariant, checked in every build (Release too,
/// unlike assert). When it does not hold, one line on stderr names the invariant, the message and
/// the source location, and the process aborts: a bug of marsadcs, never a user's mistake (those
/// are InputError).
namespace marsadcs {
[[noreturn]] void demand_failed(const char* condition, const char* message, const char* file, int line);
}  // namespace marsadcs

#define MARSADCS_DEMAND(cond, message) \
  ((cond) ? void(0) : ::marsadcs::demand_failed(#cond, message, __FILE__, __LINE__))
