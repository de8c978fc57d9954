#pragma once

// helpers shared by the test suites: running a command, a temp folder per test process

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

#include "engine/common/error.h"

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

// a fresh folder of this test process's own (mkdtemp under $TMPDIR), so concurrent runs of the
// suite, of two checkouts or of two users never share a file. removed at exit when every test of
// the process passed; kept for a look otherwise.
inline const std::filesystem::path& TestTempDir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      std::string pattern = (std::filesystem::temp_directory_path() / "pushtamp_test_XXXXXX").string();
      if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
      path = pattern;
    }
    ~Dir() {
      std::error_code ec;
      if (::testing::UnitTest::GetInstance()->Passed()) std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

// a named folder inside TestTempDir()
inline std::filesystem::path ProcessTempDir(const std::string& prefix) {
  const std::filesystem::path d = TestTempDir() / prefix;
  std::filesystem::create_directories(d);
  return d;
}

// the message of the pushtamp::Error that f throws, or "" when it throws none
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const pushtamp::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace pushtamp::testing_support
