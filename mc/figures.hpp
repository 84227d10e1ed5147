#pragma once
/// The campaign's figures as plot models (no GL): the pointing-error envelope over time
/// (median line, 90 %, 99 % and full-range bands per time bin, log axis, the nominal run's modes
/// shaded and as a strip above the bands), for the mission the same per mode over the time since
/// each switch into it, one histogram per metric (log x when its positive
/// values span more than two decades) with its requirement line and value, and scatter plots of the
/// deciding metric against every dispersed parameter (passing runs green, failing red).
#include <optional>
#include <vector>

#include "mc/outputs.hpp"
#include "render/plots/plots.hpp"

namespace marsadcs {

struct CampaignFigureInput {
  const Campaign* campaign = nullptr;
  Case kase = Case::full_mission();
  const std::vector<RunRow>* rows = nullptr;
  const Envelopes* envelopes = nullptr;
  const std::vector<Sample>* nominal = nullptr;  // run 0, for the mode shading
  FrameSize size = PlotOptions{}.size;           // [px] of the envelope plot
};

/// The metric the scatter plots show: the requirement with the lowest pass fraction over the
/// runs that exercised it (one that no run exercised has no points), else settle_s.
Metric deciding_metric(const CampaignSummary& s);

/// The requirement of c on metric m (its index), if any: the scatter plots colour by it.
std::optional<std::size_t> axis_requirement(const Campaign& c, Metric m);

/// The rows (indices into rows) the scatter plots draw for metric m: those where m is defined, at
/// most 5000 per colour (meets requirement req, misses it; one colour without req), every k-th
/// of a colour when there are more.
std::vector<std::size_t> scatter_rows(const std::vector<RunRow>& rows, Metric m, std::optional<std::size_t> req);

/// envelope.png, for the mission envelope_modes.png (per mode window), histograms.png and (when
/// something is dispersed) scatter.png.
std::vector<NamedFigure> campaign_figures(const CampaignFigureInput& in, const CampaignSummary& s);

}  // namespace marsadcs
