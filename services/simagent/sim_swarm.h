// Simulated people on a synthetic field: each walks at its own pace to the waypoint the
// planner gave it, takes a reading there with a noisy sensor and a noisy GPS fix, and waits
// for its next waypoint — publishing exactly what the gateway publishes for a phone.
// Free of DDS: the node feeds goals in and publishes what Step returns.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <bionic/msg/AgentState.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/Measurement.h>

#include "core/random.h"
#include "fields/fbm.h"
#include "session/session_spec.h"

namespace bionic::simagent {

struct SimSwarmOptions {
  int agents = 4;
  std::string agent_prefix = "sim";  // agents are <prefix>-1 … <prefix>-N
  uint64_t seed = 1;                 // the field and every agent's randomness
  double hurst = 0.7;                // the synthetic truth: an fBm field of the session grid
  // The truth spans [truth_min, truth_max] (value units); NaN: the session's value range.
  double truth_min = std::numeric_limits<double>::quiet_NaN();
  double truth_max = std::numeric_limits<double>::quiet_NaN();
  double speed_m_s = 1.4;     // mean walking speed
  double speed_spread = 0.3;  // each agent walks at speed × (1 ± spread), uniform
  double gps_noise_m = 1.0;   // standard deviation of each reported coordinate, metres
  double sensor_noise = 0.0;  // standard deviation of a reading, value units
  double measure_s = 1.0;     // time to take a reading at the waypoint, seconds
  // With no answer to a reading this long after it (the reading was rejected, say), the agent
  // measures again where it stands.
  double goal_timeout_s = 5.0;
  double state_period_s = 1.0;  // AgentState heartbeat
  // Part of every measurement id, "<agent>-r<run_id>-<seq>", so that a restarted simulator's
  // readings are new readings, not conflicting copies of the first run's. Empty: "<agent>-<seq>".
  std::string run_id;
  // Where the agents start, as in the study (search::StartRule): "centre" (the free cells
  // nearest the centre), "spread", "edges", "random" (seeded), "ring[:R]" or "file:PATH"
  // ("col,row" lines).
  std::string start = "centre";

  bool IsValid(std::string* error) const;
};

struct SimOutput {
  std::vector<msg::Measurement> readings;
  std::vector<msg::AgentState> states;
};

class SimSwarm {
 public:
  static StatusOr<std::unique_ptr<SimSwarm>> Create(const session::SessionSpec& spec,
                                                    const SimSwarmOptions& options);

  // Advances simulated time by `dt_s` seconds (wall time × time scale).
  SimOutput Step(double dt_s, int64_t now_unix_ms);
  void OnGoal(const msg::GoalAssignment& goal);

  // The truth in the session's value units, row-major from row 0.
  const std::vector<double>& truth() const { return truth_; }
  size_t readings_taken() const;
  std::vector<std::string> agent_ids() const;

 private:
  enum class Phase { kMeasuring, kWaiting, kWalking, kFinished };
  struct Agent {
    std::string id;
    double x = 0, y = 0;    // true position, local metres
    double tx = 0, ty = 0;  // walking target
    double speed = 1.0;
    Phase phase = Phase::kMeasuring;
    double timer = 0;  // seconds left measuring, or waiting since the reading
    double since_state = 1e9;
    uint32_t seq = 0;       // readings taken
    uint64_t goal_seq = 0;  // newest goal applied
    Random random{1};
  };

  SimSwarm(const session::SessionSpec& spec, const SimSwarmOptions& options);
  msg::Measurement Read(Agent* a, int64_t now_ms);
  msg::AgentState State(Agent* a, int64_t now_ms);
  void Noisy(Agent* a, double* x, double* y);

  session::SessionSpec spec_;
  SimSwarmOptions options_;
  LocalFrame frame_;
  std::vector<double> truth_;
  std::vector<Agent> agents_;
};

}  // namespace bionic::simagent
