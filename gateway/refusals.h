// The kinds of refusal the gateway answers with their own HTTP status, as Status tags
// (core/status.h): a handler tags what it refuses, and HttpStatusFor (http_api.h) is the one
// place that turns a Status into a status line. Told apart by identity, never by message text.
#pragma once

#include "core/status.h"

namespace bionic::gateway {

// The session has ended: joins, positions and late readings are refused (410).
inline constexpr StatusTag kSessionEnded{"session ended"};
// The request's state is in the way, not the request (409): a running session to delete.
inline constexpr StatusTag kStateInTheWay{"state in the way"};
// The body is over the limit (413), the head has too many lines or bytes (431), the URL is too
// long (414).
inline constexpr StatusTag kBodyTooLarge{"body too large"};
inline constexpr StatusTag kHeadTooLarge{"request head too large"};
inline constexpr StatusTag kUrlTooLong{"URL too long"};
// A body sent in chunks instead of with a Content-Length (411).
inline constexpr StatusTag kLengthRequired{"length required"};
// A Range header that asks for more than one range (416).
inline constexpr StatusTag kRangeNotSatisfiable{"range not satisfiable"};

}  // namespace bionic::gateway
