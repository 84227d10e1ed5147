#pragma once
/// The campaign page (DIR/index.html): a pure function of the campaign, its rows and summary.
/// Same stylesheet and structure as the run report; relative links only, no scripts.
#include <string>
#include <vector>

#include "mc/campaign_run.hpp"

namespace marsadcs {

struct McPageInput {
  const McPlan* plan = nullptr;
  const std::vector<RunRow>* rows = nullptr;
  const CampaignSummary* summary = nullptr;
  std::vector<std::string> plots;       // file names in plots/
  std::vector<long> worst;              // rendered runs, worst first
  double stats_seconds = 0.0;
};

/// "run_007": zero-padded to the digits of the campaign's run count.
std::string worst_dir_name(long run, long runs);

std::string campaign_html(const McPageInput& in);

}  // namespace marsadcs
