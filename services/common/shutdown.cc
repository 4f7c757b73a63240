#include "services/common/shutdown.h"

#include <atomic>
#include <csignal>

namespace arl {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void onSignal(int) { g_stop.store(true); }

}  // namespace

void installShutdownHandlers() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  // A closed terminal or a dropped SSH session: stop as on Ctrl-C (the store keeps the run).
  std::signal(SIGHUP, onSignal);
}

bool shutdownRequested() { return g_stop.load(); }
void requestShutdown() { g_stop.store(true); }
void clearShutdownRequest() { g_stop.store(false); }

}  // namespace arl
