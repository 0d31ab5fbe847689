#pragma once
#include <sstream>
#include <string>
#include <vector>

namespace micpdem {

// Cells of one CSV line split at commas, blanks around each cell trimmed; a trailing comma gives
// a last, empty cell (so a row's cell count is what the file says). No quoting: the project's
// tables are plain numbers and names.
inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    cell.erase(0, cell.find_first_not_of(" \t\r"));
    cell.erase(cell.find_last_not_of(" \t\r") + 1);
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace micpdem
