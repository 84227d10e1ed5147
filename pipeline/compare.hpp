#pragma once
/// `marsadcs compare` as a plan and one function: check both folders and the output, compare
/// metrics and scenarios (report/compare.hpp) and every image pair (render/imgdiff, on up to
/// `jobs` threads), copy the changed images and write DIR/index.html into a folder that replaces
/// DIR only when everything is written (the output-folder rule, marker .marsadcs-compare).
#include <string>

#include "report/compare.hpp"

namespace marsadcs {

struct ComparePlan {
  std::string base, now;      // the two folders
  std::string out = "compare";
  std::string tolerances;     // TOML file, "" for the defaults
  bool frames = false;        // also the animation frames CASE/frames/*.png
  int jobs = 2;               // threads comparing images
};

/// InputError (exit 2) when a folder is neither a run nor a campaign, when the kinds differ,
/// for a bad tolerances file and an output the rule refuses; runtime_error when writing fails.
CompareModel run_compare(const ComparePlan& plan);

}  // namespace marsadcs
