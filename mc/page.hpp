#pragma once
/// The campaign page (DIR/index.html): a pure function of the campaign, its rows and summary.
/// Same stylesheet and structure as the run report; relative links only. With a scatter plot the
/// page loads report.js for its hover and click; without JavaScript the page is whole.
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

std::string campaign_html(const McPageInput& in);

/// The scatter plot's points for the page's hover and click (assets/report.js), written as
/// DIR/campaign_points.js (CampaignLayout::points_script; a script assigning window.marsadcsCampaign: a page opened from disk may
/// not fetch files): the plot's geometry (plots/scatter.json), the reproduce command, and per drawn
/// point (mc/figures.hpp scatter_rows) the run, its drawn values, the deciding metric, a text of
/// its metrics and, for a rendered worst run, its folder.
std::string campaign_points_script(const McPageInput& in, const std::string& scatter_geometry);

}  // namespace marsadcs
