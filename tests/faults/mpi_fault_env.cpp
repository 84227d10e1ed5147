// Linked only into marsadcs_faultable (the marsadcs front end plus this file, built with the
// tests): MARSADCS_TEST_MPI_FAIL_RANK=R and MARSADCS_TEST_MPI_FAIL_AFTER=N make rank R fail
// before its run N + 1; MARSADCS_TEST_MPI_FAIL_HOW says how: unset or "exit" (it _exit(3)s),
// "throw" (that run throws) or "render" (its first worst run throws). See MpiFault.
#include <cstdlib>
#include <string>

#include "mc/mpi_campaign.hpp"

namespace {

marsadcs::MpiFault fault_from_env(int rank) {
  using How = marsadcs::MpiFault::How;
  const char* r = std::getenv("MARSADCS_TEST_MPI_FAIL_RANK");
  const char* n = std::getenv("MARSADCS_TEST_MPI_FAIL_AFTER");
  const char* how = std::getenv("MARSADCS_TEST_MPI_FAIL_HOW");
  if (!r || !n || std::atoi(r) != rank) return {};
  const std::string h = how ? how : "exit";
  return {std::atol(n), h == "throw" ? How::throw_run : h == "render" ? How::throw_render : How::exit};
}

const bool installed = (marsadcs::set_mpi_fault_hook(&fault_from_env), true);

}  // namespace
