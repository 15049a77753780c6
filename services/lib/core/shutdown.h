// Stopping a service cleanly on SIGINT or SIGTERM: the handler only sets a flag, and service
// loops check it at every wake-up (they wait with a timeout, never sleep blindly).
#pragma once

namespace bionic {

// Installs handlers for SIGINT and SIGTERM (idempotent).
void InstallShutdownHandlers();
bool ShutdownRequested();
// For tests and launchers that stop a loop in-process.
void RequestShutdown();

}  // namespace bionic
