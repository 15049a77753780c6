// The benchmarks' own DDS participant: on `domain`, over loopback only (the processes a benchmark
// starts run on this machine), named after the benchmark for `bionic topics`-style listings.
#pragma once

#include <memory>

#include "core/status.h"
#include "dds/participant.h"

namespace bionic::bench {

inline StatusOr<std::unique_ptr<dds::Participant>> LoopbackParticipant(int domain,
                                                                       const char* name) {
  dds::DdsOptions options;
  options.domain_id = domain;
  options.localhost_only = true;
  options.participant_name = name;
  return dds::Participant::Create(options);
}

}  // namespace bionic::bench
