#pragma once

namespace micpdem {

// SIGINT / SIGTERM for the commands that drive child `micpdem run` processes (sweep, calibrate).
// While a ForwardingStopSignals lives, either signal is recorded and forwarded at once to every
// registered child (a `kill PID` reaches only the parent; Ctrl-C in a terminal reaches the whole
// process group, and a second copy does no harm: a run stops at the end of its step either way).
// The command then starts nothing new, waits for its children, keeps what finished and exits with
// 128 + the signal. The handler does not restart system calls, so a blocking wait returns.
class ForwardingStopSignals {
 public:
  ForwardingStopSignals();
  ~ForwardingStopSignals();  // restores the previous handlers
  ForwardingStopSignals(const ForwardingStopSignals&) = delete;
  ForwardingStopSignals& operator=(const ForwardingStopSignals&) = delete;
};

// The signal received (SIGINT, SIGTERM), 0 when none.
int stop_signal_received();

// A child to forward the signal to; when the signal has already come, it is sent at once (the
// child may have been started just after the handler ran). At most 256 at a time.
void register_child(int pid);
void unregister_child(int pid);

// "SIGINT", "SIGTERM" or "signal N".
const char* stop_signal_name(int signal_number);

}  // namespace micpdem
