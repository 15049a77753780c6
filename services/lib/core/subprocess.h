// Starting and stopping child processes without a shell: the launchers supervise services
// with it, and multi-process tests start their peers with it.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace bionic {

class Subprocess {
 public:
  // Starts `argv[0]` with the given arguments; extra_env entries are "NAME=value" and are
  // added to this process's environment. stdout/stderr are inherited unless log_path is set.
  Subprocess(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env = {},
             const std::string& log_path = "");
  ~Subprocess();  // kills the child if it is still running
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  // Waits for the child to exit; returns its exit status, or -1 at the timeout, or 128+signal.
  int Wait(std::chrono::milliseconds timeout);
  // Sends `signal` (SIGTERM by default) and reaps the child.
  int Stop(int signal_number = 15, std::chrono::milliseconds timeout = std::chrono::seconds(10));
  bool running();

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
};

// Path of the running executable, so a process can start itself in another role.
std::string SelfExecutable();

// For a process started by a Subprocess (which names itself in BIONIC_PARENT_PID): have the
// kernel send it SIGTERM when that parent dies, so that a launcher or benchmark killed with
// SIGKILL leaves no services behind. Does nothing for a process started otherwise.
void StopWhenParentDies();

}  // namespace bionic
