#pragma once
// Plain CSV tables for tests (no quoting: the project's CSVs have none): cells by row and
// column name.
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.hpp"

namespace marsadcs::test {

/// Column index by name in a CSV header.
inline std::map<std::string, std::size_t> header_index(const std::string& header) {
  std::map<std::string, std::size_t> idx;
  std::stringstream ss(header);
  std::string col;
  for (std::size_t i = 0; std::getline(ss, col, ','); ++i) idx[col] = i;
  return idx;
}

/// The cells of one CSV line (a trailing comma: an empty last cell).
inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

struct CsvTable {
  std::map<std::string, std::size_t> idx;
  std::vector<std::vector<std::string>> rows;
  const std::string& at(std::size_t row, const std::string& col) const { return rows[row][idx.at(col)]; }
};

/// The file's header and rows.
inline CsvTable read_csv_table(const std::string& path) {
  CsvTable t;
  std::istringstream lines(slurp(path));
  std::string line;
  std::getline(lines, line);
  t.idx = header_index(line);
  while (std::getline(lines, line)) t.rows.push_back(split(line));
  return t;
}

}  // namespace marsadcs::test
