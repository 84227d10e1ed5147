#pragma once
/// The plots marsadcs writes, one table: for each PNG its file name, the title drawn on it, the
/// caption and alternative text the pages give it, and the part of the page that shows it. The
/// plot writer (render/plots/plots.cpp, mc/figures.cpp) takes its file names and titles from
/// here, the run page (report/html.cpp) and the campaign page (mc/page.cpp) their captions,
/// alternative texts and sections. A new plot is one row here and its figure in the writer.
#include <string>
#include <vector>

namespace marsadcs {

/// The part of a page that shows a plot.
enum class PlotSection {
  attitude,     // a run's case: the attitude plots (the summary grid first)
  estimation,   // a run's case with [sensors]: the estimation part
  wheels,       // a run's case with [wheels]: the wheel part
  environment,  // a run's case with the Mars environment's keys: the environment part
  momentum_budget,  // a run's case with [wheels] and the environment's rows: the momentum budget part
  campaign,     // a campaign's page
};

struct PlotRow {
  const char* file;     // PNG name, no folder part
  const char* title;    // the title drawn on the plot after the case's prefix ("" for the campaign's: built with counts)
  const char* caption;  // on the page (HTML)
  const char* alt;      // alternative text: what the image shows, in plain words with units
  PlotSection section;
  /// Also shown in the estimation part, beside the knowledge error (sigma_BR.png: the control
  /// error the filter's knowledge error is compared with).
  bool beside_estimation = false;
};

/// Every plot, in display order within each section.
const std::vector<PlotRow>& plot_table();

/// The row of a file; InputError-free: nullptr for a file not in the table.
const PlotRow* plot_row(const std::string& file);

/// The title of a run plot of the table (a DEMAND that the file is in it).
const char* plot_title(const char* file);

/// The files of a section in table order (with beside_estimation rows in the estimation part).
std::vector<std::string> plot_files(PlotSection section);

}  // namespace marsadcs
