// A small session for service tests: 20 × 20 cells of 2 m near the paper's field site.
#pragma once

#include <cmath>
#include <string>

#include <bionic/msg/AgentState.h>

#include "session/session_spec.h"
#include "session/square_session.h"

namespace bionic::testing {

inline session::SessionSpec TestSpec(const std::string& id, int cells = 20) {
  return session::SquareSession(id, cells, 2.0, 4, /*value_max=*/0.7);
}

// An agent active at the centre of cell (col, row).
inline msg::AgentState TestState(const session::SessionSpec& spec, const std::string& agent,
                                 int col, int row) {
  msg::AgentState s;
  s.session_id(spec.session_id);
  s.agent_id(agent);
  s.status(msg::AGENT_ACTIVE);
  s.position().east_m(spec.grid.CentreX(col));
  s.position().north_m(spec.grid.CentreY(row));
  return s;
}

inline msg::Measurement TestReading(const session::SessionSpec& spec, const std::string& agent,
                                    uint32_t seq, int col, int row, double value) {
  msg::Measurement m;
  m.session_id(spec.session_id);
  m.agent_id(agent);
  m.measurement_id(agent + "-" + std::to_string(seq));
  m.agent_seq(seq);
  m.taken_unix_ms(1765760000000LL + seq);
  m.position().east_m(spec.grid.CentreX(col));
  m.position().north_m(spec.grid.CentreY(row));
  m.position().col(col);
  m.position().row(row);
  const LatLon fix = spec.CellCentre(col, row);
  m.fix().lat_deg(fix.lat_deg);
  m.fix().lon_deg(fix.lon_deg);
  m.fix().accuracy_m(3.0);
  m.value(value);
  m.vwc_m3m3(value);
  m.temperature_c(std::nan(""));
  m.ec_us_cm(std::nan(""));
  m.source("test");
  return m;
}

// A reading by agent "a1" of session "s-1", value 0.3, for tests where only its id matters
// (a store, a journal).
inline msg::Measurement IdOnlyReading(const std::string& id) {
  msg::Measurement m;
  m.session_id("s-1");
  m.measurement_id(id);
  m.agent_id("a1");
  m.value(0.3);
  return m;
}

}  // namespace bionic::testing
