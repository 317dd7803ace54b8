#pragma once
// Column-oriented CSV output for time series (header row, then one row per sample).
#include <string>
#include <vector>

namespace bolter::analyze {

struct Column {
  std::string name;  // with unit, e.g. "t_s", "y_m"
  std::vector<double> values;
};

// Writes the columns (all of the same length) to `path`; throws std::runtime_error on failure.
void write_csv(const std::string& path, const std::vector<Column>& columns);

}  // namespace bolter::analyze
