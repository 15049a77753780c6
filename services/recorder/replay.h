// `bionic replay`: republishes a recorded session's readings into DDS — at the recorded pace,
// faster, or as fast as possible — under a new session id, so the services rerun the
// algorithm on field data while the original session stays as it was.
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "dds/participant.h"

namespace bionic::recorder {

struct ReplayOptions {
  std::string store_path;
  std::string session_id;
  std::string into_session;  // empty: <session>-replay-<unix seconds>
  double speed = 1.0;        // 1 = recorded pace, 10 = ten times faster, 0 = no waiting
  // Wait this long for the kriging service and the recorder to match before publishing.
  int match_timeout_ms = 10000;

  // Whether the options can be used; otherwise false, with "ReplayOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

Status RunReplay(dds::Participant& participant, const ReplayOptions& options,
                 const std::function<bool()>& stop, std::ostream& out);

}  // namespace bionic::recorder
