// A child process for multi-process tests: started with its stdout on a pipe, waited for a
// line, killed and reaped when the object goes, so a failing test leaves nothing running.
#pragma once

#include <string>
#include <vector>

namespace pronk::test {

class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // The next line of the child's stdout ("" on EOF or timeout).
  std::string readLine(double timeout_s = 10.0);
  // SIGTERM, then wait; returns the exit status (or -signal).
  int stop();
  int pid() const { return pid_; }

 private:
  int pid_ = -1;
  int out_ = -1;
  std::string buffer_;
};

// Path of a helper built next to the tests (PRONK_TEST_BIN_DIR set by ctest).
std::string helperPath(const std::string& name);

}  // namespace pronk::test
