// The gateway process: HTTPS for phones (and plain HTTP on loopback for the laptop), the
// Registry, and DDS — it publishes sessions, agent states and readings, and relays maps and
// goals to the phones' event streams. GatewayService (gateway_service.h) does the work; this
// wires it to DDS.
#pragma once

#include <functional>
#include <ostream>

#include "dds/participant.h"
#include "gateway/gateway_service.h"

namespace bionic::gateway {

Status RunGatewayNode(dds::Participant& participant, const GatewayOptions& options,
                      const std::function<bool()>& stop, std::ostream& out);

}  // namespace bionic::gateway
