#include "app/signals.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>

namespace mpspd {

namespace {
std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int sig) {
  if (g_signal.exchange(sig) != 0) std::_Exit(128 + sig);
}
}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}
bool stop_requested() { return g_signal.load() != 0; }
int stop_signal() { return g_signal.load(); }
void reset_stop_request() { g_signal = 0; }

}  // namespace mpspd
