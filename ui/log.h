#pragma once

#include <deque>
#include <string>

namespace pushtamp::ui {

// the studio's log: bounded, newest last; every line is also kept for scripts and tests
class Log {
 public:
  enum class Level { kInfo, kWarning, kError };
  struct Line {
    Level level = Level::kInfo;
    double time_s = 0.0;  // seconds since the studio started
    std::string text;
  };

  explicit Log(int max_lines = 500) : max_lines_(max_lines) {}

  void Info(const std::string& text) { Add(Level::kInfo, text); }
  void Warning(const std::string& text) { Add(Level::kWarning, text); }
  void Error(const std::string& text) { Add(Level::kError, text); }
  void Add(Level level, const std::string& text);
  void set_time_s(double t) { time_s_ = t; }

  const std::deque<Line>& lines() const { return lines_; }
  // how many error lines were ever added (not bounded by max_lines)
  int num_errors() const { return num_errors_; }
  // the text of the last error, "" if none
  const std::string& last_error() const { return last_error_; }
  void Clear() { lines_.clear(); }

 private:
  int max_lines_;
  double time_s_ = 0.0;
  std::deque<Line> lines_;
  int num_errors_ = 0;
  std::string last_error_;
};

const char* LevelName(Log::Level level);

}  // namespace pushtamp::ui
