// The routes of one session's people (docs/api.md): joining, the laptop revoking an agent and
// listing them, and what a phone posts and asks: its state, its goal, its readings.
#pragma once

#include <httplib.h>

#include "gateway/http_api.h"
#include "gateway/registry.h"

namespace bionic::gateway {

void RegisterAgentRoutes(httplib::Server& server, Registry& registry, Publisher& publisher);

}  // namespace bionic::gateway
