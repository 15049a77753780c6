// The rules of a session, free of state: what a request to create one may ask for (and the
// defaults it gets), the grid it is given — fixed at an origin or centred on the first agent —,
// what a posted reading must satisfy before it is looked at further, and how the session layer's
// rejections of a reading read to a phone.
#pragma once

#include <cstdint>
#include <string>

#include <api/v1/bionic_api.pb.h>
#include <bionic/msg/SessionConfig.h>

#include "core/status.h"
#include "session/session_spec.h"

namespace bionic::gateway {

namespace api = ::bionic::api::v1;

struct SessionRequestRules {
  int64_t max_grid_cells = 250000;  // width × height
};

// A creation request with its defaults filled in (variable vwc in m3/m3, values 0–0.7, SBS,
// spherical, 25 m GPS accuracy, the grid's size in `grid`), or InvalidArgument naming the field.
struct CheckedSessionRequest {
  api::CreateSessionRequest request;
  // The grid is fixed at request.grid's origin; else it is centred on the first agent's fix.
  bool fixed_grid = false;
};
StatusOr<CheckedSessionRequest> CheckSessionRequest(const api::CreateSessionRequest& request,
                                                    const SessionRequestRules& rules);

// The SessionConfig of session `session_id` made from its checked `request`. For a fixed grid,
// (lat, lon) is the origin (the south-west corner); with `centred`, it is where the first agent
// stands, which becomes the grid's centre: the origin is half the grid south and west of it.
StatusOr<msg::SessionConfig> MakeGridConfig(const std::string& session_id, int64_t created_ms,
                                            const api::CreateSessionRequest& request,
                                            double lat_deg, double lon_deg, bool centred);

// Ok while `used` is below `max`, else refuse("<what> (<max>)"): the bounds of docs/api.md
// ("Limits"), each named with its number.
Status BelowBound(size_t used, int max, Status (*refuse)(std::string), const std::string& what);

struct ReadingRules {
  int64_t max_age_ms = 7LL * 24 * 3600 * 1000;
  int64_t max_ahead_ms = 10LL * 60 * 1000;
};
// A reading's own fields, before any session state is looked at: its id, fix, time (on the
// laptop's clock, TakenOnGatewayClock), value, sensor channels and source.
Status CheckReadingRequest(const api::MeasurementRequest& r, int64_t now_ms,
                           const ReadingRules& rules);
// The phone's clock may be off by any amount this side of a year: a reading whose post says when
// it was sent (sentUnixMs) is moved by the phone's offset from the laptop's clock at that post.
inline constexpr int64_t kMaxPhoneClockOffsetMs = 366LL * 24 * 3600 * 1000;
// When the reading was taken on the laptop's clock: takenUnixMs − (sentUnixMs − now), or
// takenUnixMs when the post does not say when it was sent.
int64_t TakenOnGatewayClock(const api::MeasurementRequest& r, int64_t now_ms);
// OutOfRange when the fix is less accurate than the session takes.
Status CheckAccuracy(const api::Fix& fix, double max_accuracy_m);
// How the session layer's verdict on a reading reads to the phone (Ok for kNone).
Status RejectionStatus(session::Rejection rejection, const session::SessionSpec& spec,
                       const std::string& unit);

}  // namespace bionic::gateway
