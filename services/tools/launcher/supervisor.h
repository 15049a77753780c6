// Starts the services as child processes, restarts one that dies (a killed service restarts
// and rebuilds its state from DDS and the recorder), and stops them all on request.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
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

// How soon a child that exited is started again. A child that keeps failing at start (a store
// it cannot open, a port in use) waits twice as long after each quick exit, so a broken service
// costs a line now and then instead of a restart every second; one that ran for a while is
// restarted after the first delay again.
struct RestartPolicy {
  std::chrono::milliseconds first_delay{1000};  // after an exit of a child that had been healthy
  std::chrono::milliseconds max_delay{60000};   // the delay stops doubling here
  // A child that ran at least this long before it exited counts as healthy.
  std::chrono::milliseconds healthy_after{10000};
};

class Supervisor {
 public:
  explicit Supervisor(RestartPolicy policy = {}) : policy_(policy) {}
  void Add(ChildSpec spec);
  Status StartAll();
  // Restarts children that exited on their own, each after its delay (RestartPolicy); returns a
  // line for each event, for the launcher to print: the exit status, the last line the child
  // wrote to its log (which names what failed) and when it starts again.
  std::vector<std::string> Poll();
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
    // Set when it exited: when to start it again, and the delay that led there.
    std::optional<std::chrono::steady_clock::time_point> restart_at;
    std::chrono::milliseconds delay{0};
  };
  Status Start(Child* child);
  RestartPolicy policy_;
  std::vector<Child> children_;
  size_t restarts_ = 0;
};

}  // namespace bionic::launcher
