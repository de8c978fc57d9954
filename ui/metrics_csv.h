#pragma once

// a training run's metrics.csv (engine/rl's MetricsCsv: a header, then one row per update) as
// columns of numbers, for the training monitor panel
#include <filesystem>
#include <string>
#include <vector>

namespace pushtamp::ui {

struct MetricsTable {
  std::vector<std::string> names;
  std::vector<std::vector<float>> columns;  // columns[c][row]; a cell that is not a number is nan
  int rows() const { return columns.empty() ? 0 : static_cast<int>(columns.front().size()); }
  // -1 if absent
  int Find(const std::string& name) const;
};

// throws pushtamp::Error naming the file when it cannot be read or has no header; a last line
// without its newline (a row being written) is left out
MetricsTable ReadMetricsCsv(const std::filesystem::path& path);

}  // namespace pushtamp::ui
