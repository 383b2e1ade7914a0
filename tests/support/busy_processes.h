// Child processes that spin until this goes out of scope: the load of other programs holding the
// cores, for the tests and the benchmarks of what the Delaunay step does under it.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vector>

namespace tessa::test {

class BusyProcesses {
 public:
  explicit BusyProcesses(int count) {
    for (int k = 0; k < count; ++k) {
      const pid_t pid = fork();
      if (pid == 0)
        for (volatile unsigned long spin = 0;; ++spin) {
        }
      children_.push_back(pid);
    }
  }
  ~BusyProcesses() {
    for (pid_t pid : children_) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
  BusyProcesses(const BusyProcesses&) = delete;
  BusyProcesses& operator=(const BusyProcesses&) = delete;

 private:
  std::vector<pid_t> children_;
};

}  // namespace tessa::test
