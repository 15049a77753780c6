#include "core/subprocess.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

extern char** environ;

namespace bionic {

Subprocess::Subprocess(const std::vector<std::string>& argv,
                       const std::vector<std::string>& extra_env, const std::string& log_path) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  std::vector<std::string> env_storage;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    bool overridden = false;
    for (const std::string& extra : extra_env) {
      const std::string name = extra.substr(0, extra.find('=') + 1);
      if (entry.rfind(name, 0) == 0) overridden = true;
    }
    if (!overridden) env_storage.push_back(entry);
  }
  for (const std::string& extra : extra_env) env_storage.push_back(extra);
  // Read by StopWhenParentDies in the child.
  std::erase_if(env_storage,
                [](const std::string& e) { return e.rfind("BIONIC_PARENT_PID=", 0) == 0; });
  env_storage.push_back("BIONIC_PARENT_PID=" + std::to_string(getpid()));
  std::vector<char*> env;
  for (std::string& e : env_storage) env.push_back(e.data());
  env.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!log_path.empty()) {
    posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND,
                                     0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), env.data()) != 0) pid_ = -1;
  posix_spawn_file_actions_destroy(&actions);
}

Subprocess::~Subprocess() {
  if (started() && !reaped_) Stop(SIGKILL);
}

static int DecodeStatus(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

int Subprocess::Wait(std::chrono::milliseconds timeout) {
  if (!started()) return -1;
  if (reaped_) return DecodeStatus(status_);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const pid_t done = waitpid(pid_, &status_, WNOHANG);
    if (done == pid_) {
      reaped_ = true;
      return DecodeStatus(status_);
    }
    if (std::chrono::steady_clock::now() >= deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool Subprocess::running() {
  if (!started() || reaped_) return false;
  const pid_t done = waitpid(pid_, &status_, WNOHANG);
  if (done == pid_) {
    reaped_ = true;
    return false;
  }
  return true;
}

int Subprocess::Stop(int signal_number, std::chrono::milliseconds timeout) {
  if (!started()) return -1;
  if (!reaped_) kill(pid_, signal_number);
  int result = Wait(timeout);
  if (result == -1 && !reaped_) {
    kill(pid_, SIGKILL);
    result = Wait(std::chrono::seconds(10));
  }
  return result;
}

std::string SelfExecutable() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

void StopWhenParentDies() {
  const char* parent = std::getenv("BIONIC_PARENT_PID");
  if (parent == nullptr) return;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  // The parent may have died before the line above: then this process is already an orphan.
  if (getppid() != static_cast<pid_t>(std::atol(parent))) raise(SIGTERM);
}

}  // namespace bionic
