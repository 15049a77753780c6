// The kriging service on DDS: SessionConfig and Measurement in, MapEstimate and ServiceStatus
// out. All kriging logic is in KrigingSessions; this file only moves samples.
#pragma once

#include <functional>
#include <memory>

#include "dds/participant.h"
#include "kriging/kriging_sessions.h"
#include "kriging/ownership.h"

namespace bionic::kriging {

struct KrigingNodeOptions {
  // service.assignment kRendezvous: sessions are shared out by SessionOwnership over the
  // instances heard on ServiceStatus; kShard: the fixed --shard I/N.
  KrigingServiceOptions service;
  // With kRendezvous (its instance_id is service.instance_id's).
  OwnershipOptions ownership;
  // With kRendezvous, a fresh instance listens this long for its peers' heartbeats before it
  // takes any session, so that it does not claim what a running peer already serves.
  int peer_listen_ms = 1500;
  // After start, maps wait until some writer of readings has matched and readings (and new
  // writers) stopped arriving for this long, or until settle_max_ms: the history a restarted
  // service receives becomes one map.
  int settle_quiet_ms = 300;
  int settle_max_ms = 3000;
  int status_period_ms = 1000;
};

// Runs until `stop` returns true (it is checked at least every 100 ms).
Status RunKrigingNode(dds::Participant& participant, const KrigingNodeOptions& options,
                      const std::function<bool()>& stop);

}  // namespace bionic::kriging
