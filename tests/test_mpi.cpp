// `marsadcs mc` on MPI ranks: the same files as the single-process campaign for any number of
// ranks, and a rank that dies mid-campaign failing the command with the rank named and the
// previous folder untouched. Run under ctest like every test; tagged [mpi].
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>

#include "cli_util.hpp"
#include "mc/mpi_campaign.hpp"

using namespace marsadcs::test;
namespace fs = std::filesystem;

namespace {

// The example campaign on a 2500 s mission (two switches: the slews differ in cost between runs).
std::string write_small_campaign(const std::string& dir) {
  const std::string path = dir + "/campaign.toml";
  std::ofstream(path) << "[simulation]\nmission_duration = 2500.0\n"
                      << slurp(std::string(MARSADCS_SOURCE_DIR) + "/assets/scenarios/paper_mc.toml");
  return path;
}

// mpirun as root in the test container, more ranks than cores allowed; `timeout` turns a hang
// into a failure (120 s: the campaigns here take about a second).
std::string mpirun(int ranks, const std::string& env = "") {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + env + " exec timeout 120 mpirun -n " +
         std::to_string(ranks) + " --oversubscribe";
}

std::string mc_args(const std::string& campaign, const std::string& out, int runs) {
  return "mc --scenario '" + campaign + "' --runs " + std::to_string(runs) +
         " --worst 1 --no-frames --size 160x90 --out '" + out + "'";
}

}  // namespace

#if MARSADCS_HAVE_MPI

TEST_CASE("mc under mpirun -n 2, 3 and 8 writes the files of mc --jobs 1", "[mpi][mc][cli]") {
  const std::string dir = scratch_dir("mpi_same");
  const std::string c = write_small_campaign(dir);
  const auto one = run_marsadcs(mc_args(c, dir + "/one", 24) + " --jobs 1", dir);
  REQUIRE(one.exit_code == 0);
  const std::string runs = slurp(dir + "/one/runs.csv");
  REQUIRE(count_lines(runs) == 25);
  for (int p : {2, 3, 8}) {
    INFO("ranks: " << p);
    const std::string out = dir + "/p" + std::to_string(p);
    const auto r = run_marsadcs_with(mpirun(p), mc_args(c, out, 24), dir);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("on " + std::to_string(p) + " MPI ranks") != std::string::npos);
    // Rows at their run index, the statistics over them, the envelope counts summed: the same
    // bytes. The envelope figure is drawn from the reduced histograms, so it must match too.
    CHECK(slurp(out + "/runs.csv") == runs);
    CHECK(slurp(out + "/summary.csv") == slurp(dir + "/one/summary.csv"));
    CHECK(slurp(out + "/plots/envelope.png") == slurp(dir + "/one/plots/envelope.png"));
    // The worst run, rendered by rank 0's fork pool after MPI_Init, is there as in one process.
    std::size_t worst = 0;
    for (const auto& e : fs::directory_iterator(out + "/worst")) worst += e.is_directory();
    CHECK(worst == 1);
  }
}

TEST_CASE("mc under mpirun: a rank that exits mid-campaign fails it naming the rank; the old folder stays",
          "[mpi][mc][cli]") {
  const std::string dir = scratch_dir("mpi_fault");
  const std::string c = write_small_campaign(dir);
  const std::string out = dir + "/mc";
  REQUIRE(run_marsadcs(mc_args(c, out, 8) + " --jobs 1", dir).exit_code == 0);
  const std::string before = slurp(out + "/runs.csv") + slurp(out + "/provenance.toml");
  // Rank 1 _exit(3)s before its sixth run (test-only variables in mc/mpi_campaign.cpp); 400 runs
  // so the campaign is still going when it does.
  const auto r = run_marsadcs_with(mpirun(2, "MARSADCS_TEST_MPI_FAIL_RANK=1 MARSADCS_TEST_MPI_FAIL_AFTER=5"),
                                   mc_args(c, out, 400), dir);
  INFO(r.err);
  CHECK(r.exit_code != 0);
  CHECK(r.exit_code != 124);  // not ended by the hang guard
  // Rank 0's one line names the rank and the runs it held; mpirun's report names it too.
  CHECK(r.err.find("marsadcs mc: error: ") != std::string::npos);
  CHECK(r.err.find("rank 1 held runs ") != std::string::npos);
  CHECK(slurp(out + "/runs.csv") + slurp(out + "/provenance.toml") == before);
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

#else

TEST_CASE("mc built without MPI says how to get the MPI build when started by mpirun", "[mpi][mc][cli]") {
  const std::string dir = scratch_dir("mpi_missing");
  const std::string c = write_small_campaign(dir);
  const auto r = run_marsadcs_with("OMPI_COMM_WORLD_SIZE=2", mc_args(c, dir + "/mc", 4), dir);
  CHECK(r.exit_code == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.find("libopenmpi-dev") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/mc"));
}

#endif
