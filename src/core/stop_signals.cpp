#include "core/stop_signals.hpp"

#include <signal.h>

#include <csignal>

namespace micpdem {

namespace {

constexpr int kMaxChildren = 256;
volatile std::sig_atomic_t g_signal = 0;
// Read by the handler: a slot is 0 or a child's pid. Plain stores of an int are atomic enough for
// a handler on the same thread, and a late registration is covered by register_child itself.
volatile pid_t g_children[kMaxChildren] = {};

extern "C" void forward_stop(int signal_number) {
  g_signal = signal_number;
  for (int i = 0; i < kMaxChildren; ++i) {
    const pid_t pid = g_children[i];
    if (pid > 0) ::kill(pid, signal_number);
  }
}

struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

}  // namespace

ForwardingStopSignals::ForwardingStopSignals() {
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = forward_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: waitpid returns EINTR
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

ForwardingStopSignals::~ForwardingStopSignals() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

int stop_signal_received() { return g_signal; }

void register_child(int pid) {
  for (int i = 0; i < kMaxChildren; ++i) {
    if (g_children[i] == 0) {
      g_children[i] = pid;
      break;
    }
  }
  if (g_signal != 0) ::kill(pid, g_signal);
}

void unregister_child(int pid) {
  for (int i = 0; i < kMaxChildren; ++i) {
    if (g_children[i] == pid) g_children[i] = 0;
  }
}

const char* stop_signal_name(int signal_number) {
  if (signal_number == SIGINT) return "SIGINT";
  if (signal_number == SIGTERM) return "SIGTERM";
  return "a signal";
}

}  // namespace micpdem
