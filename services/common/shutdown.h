// Cooperative shutdown on SIGINT / SIGTERM / SIGHUP: services poll the flag in their event loop and
// leave it, so every DDS entity is deleted (a killed process leaves its peers waiting for a lease).
#pragma once

namespace arl {

void installShutdownHandlers();
bool shutdownRequested();
void requestShutdown();
// Withdraws a request (tests that run and stop several loops in one process).
void clearShutdownRequest();

}  // namespace arl
