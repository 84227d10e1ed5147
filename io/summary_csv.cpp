#include "io/summary_csv.hpp"

#include <charconv>
#include <cmath>
#include <map>

#include "engine/types.hpp"
#include "process/files.hpp"

namespace marsadcs {

std::string summary_csv_header() {
  std::string h;
  for (const char* c : kSummaryCsvColumns) h += (h.empty() ? "" : ",") + std::string(c);
  return h;
}

SummaryCsvLine& SummaryCsvLine::set(std::string_view column, std::string text) {
  const std::size_t i = summary_csv_column(column);
  if (i == 0) throw std::out_of_range("summary.csv: the metric column is the row's name");
  cells_[i - 1] = std::move(text);
  return *this;
}

std::string SummaryCsvLine::str() const {
  std::string line = name_;
  for (const std::string& c : cells_) line += "," + c;
  return line + "\n";
}

namespace {

std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos || cells.size() > kSummaryCsvColumns.size()) return cells;
    start = comma + 1;
  }
}

bool name_ok(std::string_view name) {
  if (name.empty() || name.size() > kMaxSummaryNameBytes) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

}  // namespace

std::vector<SummaryRow> parse_summary_csv(std::string_view text, const std::string& source) {
  std::vector<SummaryRow> rows;
  std::map<std::string, int, std::less<>> seen;  // name -> line
  int no = 0;
  bool header = false;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(start, nl - start);
    start = nl + 1;
    ++no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = source + ":" + std::to_string(no) + ": ";
    if (!header) {
      if (line != summary_csv_header())
        throw InputError(where + "header must be " + summary_csv_header() + ", not " + quoted_excerpt(line));
      header = true;
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string_view> cells = split_cells(line);
    if (cells.size() != kSummaryCsvColumns.size())
      throw InputError(where + (cells.size() > kSummaryCsvColumns.size() ? "more than " : "") + std::to_string(cells.size()) +
                       " cells, expected " + std::to_string(kSummaryCsvColumns.size()));
    if (!name_ok(cells[0]))
      throw InputError(where + "metric name " + quoted_excerpt(cells[0]) + " must be 1 to " +
                       std::to_string(kMaxSummaryNameBytes) + " letters, digits or _");
    if (auto [it, fresh] = seen.emplace(std::string(cells[0]), no); !fresh)
      throw InputError(where + "metric '" + std::string(cells[0]) + "' again (first on line " + std::to_string(it->second) + ")");
    if (rows.size() == kMaxSummaryRows)
      throw InputError(where + "more than " + std::to_string(kMaxSummaryRows) + " rows; a campaign writes far fewer");
    SummaryRow r{std::string(cells[0]), no, {}};
    for (std::size_t i = 1; i < cells.size(); ++i) {
      const std::string_view c = cells[i];
      if (c.empty()) continue;  // a statistic that does not apply to this row
      const std::string column = kSummaryCsvColumns[i];
      double v = 0;
      const auto res = std::from_chars(c.data(), c.data() + c.size(), v);
      if (res.ec != std::errc() || res.ptr != c.data() + c.size() || !std::isfinite(v))
        throw InputError(where + column + ": " + quoted_excerpt(c) + " is not a number (finite, decimal)");
      if (i == kSummaryCsvN && !(v >= 0 && v == std::floor(v)))
        throw InputError(where + column + ": " + quoted_excerpt(c) + " must be a whole number >= 0");
      if (i >= kSummaryCsvPassFraction && !(v >= 0 && v <= 1))
        throw InputError(where + column + ": " + quoted_excerpt(c) + " must be in [0, 1]");
      r.cells[i - 1] = v;
    }
    rows.push_back(std::move(r));
  }
  if (!header) throw InputError(source + ":1: empty file; rerun the campaign");
  return rows;
}

std::vector<SummaryRow> read_summary_csv(const std::string& path) {
  return parse_summary_csv(read_file(path, "campaign summary", kMaxSummaryCsvBytes), path);
}

}  // namespace marsadcs
