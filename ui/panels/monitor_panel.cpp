// the training monitor: a run's metrics.csv plotted column by column (imgui's PlotLines),
// reloaded on a worker whenever the file grows
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "ui/metrics_csv.h"
#include "ui/panel.h"

namespace pushtamp::ui {

namespace {

class MonitorPanel : public Panel {
 public:
  const char* title() const override { return "Training"; }
  const char* slot() const override { return "log"; }

  void Draw(StudioState& s, JobQueue& jobs) override {
    if (s.metrics_path != shown_path_) {
      shown_path_ = s.metrics_path;
      std::snprintf(path_, sizeof(path_), "%s", shown_path_.c_str());
      loaded_size_ = -1;
    }
    ImGui::SetNextItemWidth(-70);
    if (ImGui::InputText("##metrics", path_, sizeof(path_))) {
      s.metrics_path = shown_path_ = path_;
      loaded_size_ = -1;
    }
    RecordWidget(s, "monitor.path");
    ImGui::SameLine();
    if (ImGui::Button("Reload")) loaded_size_ = -1;
    RecordWidget(s, "monitor.reload");
    Poll(s, jobs);
    if (!error_.empty()) StatusText(s, false, error_);
    const std::shared_ptr<const MetricsTable> table = s.metrics;
    if (!table || table->rows() == 0) {
      ImGui::TextDisabled(path_[0] ? "no rows yet" : "the path of a run's metrics.csv (pushtamp train-pusher --out DIR)");
      return;
    }
    ImGui::Text("%d updates", table->rows());
    RecordWidget(s, "monitor.rows");
    ImGui::BeginChild("##plots");
    const float width = std::max(ImGui::GetContentRegionAvail().x * 0.5f - 8.0f, 60.0f);
    int shown = 0;
    for (size_t c = 0; c < table->names.size(); ++c) {
      const std::string& name = table->names[c];
      if (name == "update" || name == "global_step") continue;
      const std::vector<float>& col = table->columns[c];
      float lo = INFINITY, hi = -INFINITY;
      for (float x : col) {
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
      }
      if (!std::isfinite(lo)) continue;
      if (shown++ % 2) ImGui::SameLine();
      char overlay[96];
      std::snprintf(overlay, sizeof(overlay), "%s %.4g", name.c_str(), col.back());
      ImGui::PlotLines(("##" + name).c_str(), col.data(), static_cast<int>(col.size()), 0, overlay, lo,
                       hi > lo ? hi : lo + 1.0f, ImVec2(width, 48));
      RecordWidget(s, "monitor.plot." + name);
    }
    ImGui::EndChild();
  }

  // stat the file twice a second; a worker reads it when its size changed
  void Poll(StudioState& s, JobQueue& jobs) {
    if (!path_[0] || jobs.busy("monitor")) return;
    if (s.time_s - last_poll_s_ < 0.5 && loaded_size_ >= 0) return;
    last_poll_s_ = s.time_s;
    std::error_code ec;
    const std::filesystem::path path(path_);
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) {
      error_ = path.string() + ": " + ec.message();
      return;
    }
    if (static_cast<long long>(size) == loaded_size_) return;
    loaded_size_ = static_cast<long long>(size);
    jobs.Submit("monitor", [this, path](const CancelFlag&) -> JobQueue::Apply {
      try {
        auto table = std::make_shared<const MetricsTable>(ReadMetricsCsv(path));
        return [this, table](StudioState& st) {
          st.metrics = table;
          error_.clear();
        };
      } catch (const std::exception& e) {
        const std::string what = e.what();
        return [this, what](StudioState&) { error_ = what; };
      }
    });
  }

 private:
  char path_[512] = {0};
  std::string shown_path_;
  long long loaded_size_ = -1;
  double last_poll_s_ = -1.0;
  std::string error_;
};

}  // namespace

std::unique_ptr<Panel> MakeMonitorPanel() { return std::make_unique<MonitorPanel>(); }

}  // namespace pushtamp::ui
