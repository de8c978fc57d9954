#pragma once

// helpers shared by the test suites: running a command, a temp folder per test process

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace pushtamp::testing_support {

struct ShellRun {
  int status = -1;     // as pclose returns it; WEXITSTATUS(status) is the exit code
  std::string output;  // stdout and stderr together
  int exit_code() const { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }
};

// runs a shell command, capturing stdout and stderr
inline ShellRun RunShell(const std::string& command) {
  ShellRun run;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) run.output.append(buf.data(), n);
  run.status = pclose(pipe);
  return run;
}

// a folder of this process's own, so parallel test runs do not share files
inline std::filesystem::path ProcessTempDir(const std::string& prefix) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / (prefix + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace pushtamp::testing_support
