#include "runtime/simulation/stop_request.hpp"

#include <csignal>

namespace dyson::runtime::simulation {
namespace {

// sig_atomic_t and volatile: the only object a handler may portably write (C++17 [support.signal]).
volatile std::sig_atomic_t requested = 0;

extern "C" void on_stop_signal(int signal) {
  requested = signal;
}

}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART | SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int stop_requested() {
  return requested;
}

void request_stop(int signal) {
  requested = signal;
}

void clear_stop_request() {
  requested = 0;
}

const char* signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

}  // namespace dyson::runtime::simulation
