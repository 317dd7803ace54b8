#include "csv.hpp"

#include <fstream>
#include <stdexcept>

namespace bolter::analyze {

void write_csv(const std::string& path, const std::vector<Column>& columns) {
  if (columns.empty()) throw std::runtime_error("csv " + path + ": no columns");
  const std::size_t rows = columns.front().values.size();
  for (const auto& c : columns) {
    if (c.values.size() != rows) {
      throw std::runtime_error("csv " + path + ": column " + c.name + " has " +
                               std::to_string(c.values.size()) + " rows, expected " +
                               std::to_string(rows));
    }
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error("csv " + path + ": cannot open for writing");
  out.precision(17);
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i].name;
  out << "\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i].values[r];
    out << "\n";
  }
  if (!out) throw std::runtime_error("csv " + path + ": write failed");
}

}  // namespace bolter::analyze
