// The event stream of docs/api.md (Server-Sent Events): a fresh stream starts from the
// session's current state (Registry::Snapshot), a resumed one replays what it missed from the
// EventHub, and an idle one hears a heartbeat. Each open stream holds a slot of the
// StreamCounter and a connection thread.
#pragma once

#include <memory>

#include <httplib.h>

#include "gateway/connection_guard.h"
#include "gateway/event_hub.h"
#include "gateway/http_api.h"
#include "gateway/registry.h"
#include "gateway/routes.h"

namespace bionic::gateway {

// `guard`: the listener's (null: none); `heartbeat_ms`: HttpApiOptions::heartbeat_ms.
void RegisterEventRoutes(Routes& routes, Registry& registry, EventHub& hub,
                         std::shared_ptr<StreamCounter> streams, ConnectionGuard* guard,
                         int heartbeat_ms);

}  // namespace bionic::gateway
