// A session as the services use it: the SessionConfig message, checked once and turned into
// the grid, local frame, obstacles and planning settings the libraries take. Also the one
// place where a reading is checked against its session.
#pragma once

#include <optional>
#include <string>

#include <bionic/msg/Measurement.h>
#include <bionic/msg/SessionConfig.h>

#include "core/geo.h"
#include "core/grid.h"
#include "core/status.h"
#include "fields/obstacles.h"
#include "geostat/variogram_model.h"
#include "search/planner.h"
#include "search/start_rule.h"

namespace bionic::session {

// Limits on identifiers, shared by every boundary (gateway, services, store).
inline constexpr size_t kMaxIdLength = 64;
// A gateway measurement id is "<agent id>:<the phone's reading id>" (64 + 1 + 128).
inline constexpr size_t kMaxMeasurementIdLength = 200;
inline constexpr int kMaxGridCells = 1000;  // per side
// An agent silent this long has left: the planner drops it from the partition and the
// dashboard shows it "gone" (one figure, so that the two agree).
inline constexpr int64_t kAgentSilenceTimeoutMs = 60000;
// Start spots are laid out for this many people unless the session says otherwise (the paper's
// field team), and for at most kMaxStartTeamSize.
inline constexpr int kDefaultStartTeamSize = 4;
inline constexpr int kMaxStartTeamSize = 256;

struct SessionSpec {
  std::string session_id;
  uint64_t revision = 0;
  bool active = true;
  // The grid in the local frame: origin at (0, 0), which is the WGS84 origin of the config.
  GridSpec grid;
  double origin_lat_deg = 0.0;
  double origin_lon_deg = 0.0;
  double origin_height_m = 0.0;
  fields::ObstacleMask obstacles;
  std::string strategy = search::kDefaultStrategy;  // registered (search/strategy.h)
  search::SbsWeights weights;
  bool auto_goal_weight = false;  // prefer_current_goal follows the live agent count
  double value_min = 0.0;
  double value_max = 1.0;
  uint32_t reading_budget = 0;
  geostat::ModelType variogram_model = geostat::ModelType::kSpherical;
  // Where each person starts (SessionConfig.start): "" (the planner's first goal), "users"
  // (people choose) or a start rule whose spots for `start_team_size` people are the first
  // goals, in the order people join.
  std::string start;
  int start_team_size = kDefaultStartTeamSize;

  LocalFrame frame() const { return LocalFrame(origin_lat_deg, origin_lon_deg, origin_height_m); }
  // The weights to plan with when `live_agents` take part.
  search::SbsWeights WeightsFor(int live_agents) const;
  // The start rule whose spots are the first goals, when `start` names one.
  std::optional<search::StartRule> StartSpots() const;
  // WGS84 of a cell's centre.
  LatLon CellCentre(int col, int row) const;
};

// Checks a session's start ("", "users" or a start rule other than a file); the message names
// `field`.
Status CheckStart(const std::string& start, int team_size, const std::string& field);

// Checks a SessionConfig; the message names the field and the rule.
StatusOr<SessionSpec> SpecFromConfig(const msg::SessionConfig& config);
// The inverse, for launchers and tests: a config with the given fields.
msg::SessionConfig ConfigFromSpec(const SessionSpec& spec);

// Why a reading is not accepted; each reason is counted by the services.
enum class Rejection {
  kNone,
  kMalformed,  // empty or overlong ids
  kNotFinite,  // NaN or infinite value or position
  kOutsideGrid,
  kInObstacle,
  kOutOfRange,  // value outside [value_min, value_max]
  kInactiveSession,
};
const char* RejectionName(Rejection r);

// The cell of the reading (from its local position) when it is acceptable.
Rejection CheckReading(const SessionSpec& spec, const msg::Measurement& m, int* col, int* row);

// FNV-1a of the session id: which of `count` kriging instances serves it.
uint32_t ShardOf(const std::string& session_id, uint32_t count);

}  // namespace bionic::session
