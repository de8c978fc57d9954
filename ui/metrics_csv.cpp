#include "ui/metrics_csv.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/common/error.h"

namespace pushtamp::ui {

int MetricsTable::Find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}
}  // namespace

MetricsTable ReadMetricsCsv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot read the metrics file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  MetricsTable t;
  size_t pos = 0;
  bool header = true;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a row still being written
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = Split(line);
    if (header) {
      t.names = cells;
      t.columns.assign(cells.size(), {});
      header = false;
      continue;
    }
    for (size_t c = 0; c < t.names.size(); ++c) {
      float v = std::nanf("");
      if (c < cells.size()) {
        char* stop = nullptr;
        const float x = std::strtof(cells[c].c_str(), &stop);
        if (stop && stop != cells[c].c_str() && *stop == 0) v = x;
      }
      t.columns[c].push_back(v);
    }
  }
  if (header) throw Error(path.string() + ": no header line (expected engine/rl's metrics.csv)");
  return t;
}

}  // namespace pushtamp::ui
