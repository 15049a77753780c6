// The recorder service: stores every sample of every topic in the session store, and is the
// system's persistence source. It keeps each active session's configuration, readings, goals
// and newest map on transient-local writers of its own — loaded from the store at start, then
// mirrored as new samples are stored — so a kriging or planner process that restarts rebuilds
// from it even when the original writers are gone (or the whole system restarted). The logic
// is Recorder.
#pragma once

#include <functional>

#include "dds/participant.h"
#include "recorder/recorder.h"

namespace bionic::recorder {

Status RunRecorderNode(dds::Participant& participant, const RecorderOptions& options,
                       const std::function<bool()>& stop);

}  // namespace bionic::recorder
