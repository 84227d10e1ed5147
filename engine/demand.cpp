#include "engine/demand.hpp"

#include <cstdio>
#include <cstdlib>

namespace marsadcs {

void demand_failed(const char* condition, const char* message, const char* file, int line) {
  std::fprintf(stderr, "marsadcs: internal error: invariant `%s` broken (%s) at %s:%d; please report it\n", condition,
               message, file, line);
  std::abort();
}

}  // namespace marsadcs
