// `bionic analyze`: the paper's field analysis. A ground-truth map is kriged from the readings
// of several sessions on the same field — for each session from the *other* sessions' readings
// (leave-one-out, so a session is not scored against itself), or from all of them pooled, the
// session included; then each session is replayed reading by reading, and CA50…CA99 and SSE
// against its truth are computed after every reading. Sessions carry labels (the start
// strategy, given; the cell size, from the session) and the map after K readings is written
// for each (the paper shows them after 80).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::analysis {

struct AnalyzeOptions {
  std::string store_path;
  std::vector<std::string> sessions;  // the first one's grid is the reference
  std::string out_dir;
  // Each session's truth from the other sessions (true), or from all of them (false). With one
  // session, or fewer than 3 readings in the others, the pooled truth is used and said so.
  bool leave_one_out = true;
  // Start strategy per session id (e.g. "centre", "edges", "user", "wander"), for the report.
  std::vector<std::pair<std::string, std::string>> starts;
  // The map after this many readings of each session (all, when it has fewer).
  int map_after = 80;

  // Whether the options can be used; otherwise false, with "AnalyzeOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

Status RunFieldAnalysis(const AnalyzeOptions& options, std::ostream& out);

}  // namespace bionic::analysis
