#include "ui/log.h"

namespace pushtamp::ui {

void Log::Add(Level level, const std::string& text) {
  lines_.push_back(Line{level, time_s_, text});
  while (static_cast<int>(lines_.size()) > max_lines_) lines_.pop_front();
  if (level == Level::kError) {
    ++num_errors_;
    last_error_ = text;
  }
}

const char* LevelName(Log::Level level) {
  switch (level) {
    case Log::Level::kInfo: return "info";
    case Log::Level::kWarning: return "warn";
    case Log::Level::kError: return "error";
  }
  return "?";
}

}  // namespace pushtamp::ui
