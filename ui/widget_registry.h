#pragma once

#include <map>
#include <string>
#include <vector>

namespace pushtamp::ui {

// where each named, clickable widget was drawn in the last frame (display pixels), so scripts
// can aim the mouse at "push.execute" instead of at coordinates
struct WidgetRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool enabled = true;
  float cx() const { return 0.5f * (x0 + x1); }
  float cy() const { return 0.5f * (y0 + y1); }
};

class WidgetRegistry {
 public:
  void Clear() { rects_.clear(); }
  void Record(const std::string& name, const WidgetRect& rect) { rects_[name] = rect; }
  // nullptr if not drawn in the last frame
  const WidgetRect* Find(const std::string& name) const {
    const auto it = rects_.find(name);
    return it == rects_.end() ? nullptr : &it->second;
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& [name, rect] : rects_) names.push_back(name);
    return names;
  }

 private:
  std::map<std::string, WidgetRect> rects_;
};

}  // namespace pushtamp::ui
