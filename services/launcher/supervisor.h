// Starts the services as child processes, restarts one that dies (a killed service restarts
// and rebuilds its state from DDS and the recorder), and stops them all on request.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/subprocess.h"

namespace bionic::launcher {

struct ChildSpec {
  std::string name;               // "kriging", for messages
  std::vector<std::string> argv;  // argv[0] is the executable
  std::vector<std::string> env;   // NAME=value added to the environment
  std::string log_path;           // stdout and stderr go here; empty inherits ours
  bool restart = true;            // start again when it exits on its own
};

class Supervisor {
 public:
  void Add(ChildSpec spec);
  Status StartAll();
  // Restarts children that exited on their own (no more than once per `backoff`); returns a
  // line for each event, for the launcher to print.
  std::vector<std::string> Poll(std::chrono::milliseconds backoff = std::chrono::seconds(1));
  // SIGTERM to every child, SIGKILL after `grace`.
  void StopAll(std::chrono::milliseconds grace = std::chrono::seconds(10));
  // The same for the child called `name`, which is not restarted after.
  void Stop(const std::string& name, std::chrono::milliseconds grace = std::chrono::seconds(10));
  size_t running();
  size_t restarts() const { return restarts_; }

 private:
  struct Child {
    ChildSpec spec;
    std::unique_ptr<Subprocess> process;
    std::chrono::steady_clock::time_point started;
  };
  Status Start(Child* child);
  std::vector<Child> children_;
  size_t restarts_ = 0;
};

}  // namespace bionic::launcher
