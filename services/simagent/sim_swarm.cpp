#include "simagent/sim_swarm.h"

#include <algorithm>
#include <cmath>

#include "search/start_rule.h"

namespace bionic::simagent {

bool SimSwarmOptions::IsValid(std::string* error) const {
  if (agents < 1 || agents > 256) {
    *error = "SimSwarmOptions.agents must be between 1 and 256";
    return false;
  }
  if (agent_prefix.empty() || agent_prefix.size() > 40) {
    *error = "SimSwarmOptions.agent_prefix must have 1 to 40 characters";
    return false;
  }
  if (!(speed_m_s > 0) || !(speed_spread >= 0 && speed_spread < 1)) {
    *error = "SimSwarmOptions.speed_m_s must be > 0 and speed_spread in [0, 1)";
    return false;
  }
  if (!std::isnan(truth_min) && !(truth_min < truth_max)) {
    *error = "SimSwarmOptions.truth_min must be below truth_max";
    return false;
  }
  if (!(gps_noise_m >= 0) || !(sensor_noise >= 0) || !(measure_s >= 0)) {
    *error = "SimSwarmOptions.gps_noise_m, sensor_noise and measure_s must be ≥ 0";
    return false;
  }
  if (!(goal_timeout_s > 0) || !(state_period_s > 0)) {
    *error = "SimSwarmOptions.goal_timeout_s and state_period_s must be > 0";
    return false;
  }
  return true;
}

SimSwarm::SimSwarm(const session::SessionSpec& spec, const SimSwarmOptions& options)
    : spec_(spec), options_(options), frame_(spec.frame()) {}

StatusOr<std::unique_ptr<SimSwarm>> SimSwarm::Create(const session::SessionSpec& spec,
                                                     const SimSwarmOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  std::unique_ptr<SimSwarm> swarm(new SimSwarm(spec, options));
  fields::FbmOptions fbm;
  fbm.width = spec.grid.width;
  fbm.height = spec.grid.height;
  fbm.hurst = options.hurst;
  StatusOr<fields::Field> field = fields::FractionalBrownianField(fbm, options.seed);
  if (!field.ok()) return field.status();
  const double lo = std::isnan(options.truth_min) ? spec.value_min : options.truth_min;
  const double hi = std::isnan(options.truth_max) ? spec.value_max : options.truth_max;
  for (double v : field->values) swarm->truth_.push_back(lo + v * (hi - lo));
  // Start by one of the study's start rules (the free cells nearest the centre by default,
  // like the study and the paper's field start).
  StatusOr<search::StartRule> rule = search::StartRule::Parse(options.start);
  if (!rule.ok()) return rule.status();
  StatusOr<std::vector<search::Cell>> cells =
      search::StartCells(*rule, spec.obstacles, options.agents, options.seed);
  if (!cells.ok()) return cells.status();
  if (static_cast<int>(cells->size()) < options.agents) {
    return Status::InvalidArgument("fewer free cells than agents");
  }
  for (int i = 0; i < options.agents; ++i) {
    const search::Cell& c = (*cells)[static_cast<size_t>(i)];
    Agent a;
    a.id = options.agent_prefix + "-" + std::to_string(i + 1);
    a.x = spec.grid.CentreX(c.col);
    a.y = spec.grid.CentreY(c.row);
    a.random = Random(Random::Derive(options.seed, 1000 + static_cast<uint64_t>(i)));
    a.speed = options.speed_m_s * (1.0 + options.speed_spread * (2.0 * a.random.Uniform() - 1.0));
    a.timer = options.measure_s * a.random.Uniform();  // people do not start in lockstep
    swarm->agents_.push_back(std::move(a));
  }
  return swarm;
}

std::vector<std::string> SimSwarm::agent_ids() const {
  std::vector<std::string> ids;
  for (const Agent& a : agents_) ids.push_back(a.id);
  return ids;
}

size_t SimSwarm::readings_taken() const {
  size_t n = 0;
  for (const Agent& a : agents_) n += a.seq;
  return n;
}

void SimSwarm::Noisy(Agent* a, double* x, double* y) {
  // GPS noise, kept inside the field (a real fix outside it would be rejected, and the person
  // would step back in).
  const double margin = 1e-6 * spec_.grid.cell_size_m;
  *x = std::clamp(a->x + options_.gps_noise_m * a->random.Normal(), margin,
                  spec_.grid.WidthM() - margin);
  *y = std::clamp(a->y + options_.gps_noise_m * a->random.Normal(), margin,
                  spec_.grid.HeightM() - margin);
}

msg::Measurement SimSwarm::Read(Agent* a, int64_t now_ms) {
  msg::Measurement m;
  ++a->seq;
  m.session_id(spec_.session_id);
  m.agent_id(a->id);
  m.measurement_id(a->id + "-" + (options_.run_id.empty() ? "" : "r" + options_.run_id + "-") +
                   std::to_string(a->seq));
  m.agent_seq(a->seq);
  m.taken_unix_ms(now_ms);
  m.published_unix_ms(now_ms);
  double x, y;
  Noisy(a, &x, &y);
  const LatLon fix = frame_.ToWgs84(x, y);
  m.fix().lat_deg(fix.lat_deg);
  m.fix().lon_deg(fix.lon_deg);
  m.fix().accuracy_m(2.0 * options_.gps_noise_m);
  m.position().east_m(x);
  m.position().north_m(y);
  int col = -1, row = -1;
  spec_.grid.CellOf(x, y, &col, &row);
  m.position().col(col);
  m.position().row(row);
  // The sensor is where the person really stands.
  int true_col = 0, true_row = 0;
  spec_.grid.CellOf(a->x, a->y, &true_col, &true_row);
  const double value =
      truth_[spec_.grid.Index(true_col, true_row)] + options_.sensor_noise * a->random.Normal();
  m.value(std::clamp(value, spec_.value_min, spec_.value_max));
  m.vwc_m3m3(m.value());
  m.temperature_c(std::nan(""));
  m.ec_us_cm(std::nan(""));
  m.sensor_id("simulated-" + a->id);
  m.source("simagent");
  return m;
}

msg::AgentState SimSwarm::State(Agent* a, int64_t now_ms) {
  msg::AgentState s;
  s.session_id(spec_.session_id);
  s.agent_id(a->id);
  s.stamp_unix_ms(now_ms);
  s.display_name(a->id);
  s.status(msg::AGENT_ACTIVE);
  double x, y;
  Noisy(a, &x, &y);
  const LatLon fix = frame_.ToWgs84(x, y);
  s.fix().lat_deg(fix.lat_deg);
  s.fix().lon_deg(fix.lon_deg);
  s.fix().accuracy_m(2.0 * options_.gps_noise_m);
  s.position().east_m(x);
  s.position().north_m(y);
  int col = -1, row = -1;
  spec_.grid.CellOf(x, y, &col, &row);
  s.position().col(col);
  s.position().row(row);
  s.heading_deg(std::nan(""));
  s.readings(a->seq);
  s.source("simagent");
  return s;
}

void SimSwarm::OnGoal(const msg::GoalAssignment& goal) {
  if (goal.session_id() != spec_.session_id) return;
  for (Agent& a : agents_) {
    if (a.id != goal.agent_id()) continue;
    // A goal answering a reading this simulator has not taken was given to an earlier run of it
    // (restarted, it gets the planner's goals from DDS): its readings continue that count, or
    // the planner would take them for old news.
    if (goal.for_agent_seq() > a.seq) a.seq = goal.for_agent_seq();
    if (goal.seq() <= a.goal_seq || a.phase == Phase::kFinished) continue;
    a.goal_seq = goal.seq();
    if (goal.finished()) {
      a.phase = Phase::kFinished;
      return;
    }
    if (!spec_.grid.Contains(goal.waypoint().col(), goal.waypoint().row())) return;
    // People stand somewhere in the cell, not on its exact centre.
    const double jitter = 0.3 * spec_.grid.cell_size_m;
    a.tx = spec_.grid.CentreX(goal.waypoint().col()) + jitter * (2.0 * a.random.Uniform() - 1.0);
    a.ty = spec_.grid.CentreY(goal.waypoint().row()) + jitter * (2.0 * a.random.Uniform() - 1.0);
    // A goal that answers an older reading while the agent is measuring waits its turn.
    if (a.phase != Phase::kMeasuring) a.phase = Phase::kWalking;
    return;
  }
}

SimOutput SimSwarm::Step(double dt_s, int64_t now_ms) {
  SimOutput out;
  for (Agent& a : agents_) {
    switch (a.phase) {
      case Phase::kMeasuring:
        a.timer -= dt_s;
        if (a.timer <= 0) {
          out.readings.push_back(Read(&a, now_ms));
          a.phase = Phase::kWaiting;
          a.timer = 0;
        }
        break;
      case Phase::kWaiting:
        a.timer += dt_s;
        if (a.timer >= options_.goal_timeout_s) {
          a.phase = Phase::kMeasuring;
          a.timer = options_.measure_s;
        }
        break;
      case Phase::kWalking: {
        const double dx = a.tx - a.x, dy = a.ty - a.y;
        const double d = std::hypot(dx, dy);
        const double step = a.speed * dt_s;
        if (d <= step) {
          a.x = a.tx;
          a.y = a.ty;
          a.phase = Phase::kMeasuring;
          a.timer = options_.measure_s;
        } else {
          a.x += dx / d * step;
          a.y += dy / d * step;
        }
        break;
      }
      case Phase::kFinished:
        break;
    }
    a.since_state += dt_s;
    if (a.since_state >= options_.state_period_s) {
      out.states.push_back(State(&a, now_ms));
      a.since_state = 0;
    }
  }
  return out;
}

}  // namespace bionic::simagent
