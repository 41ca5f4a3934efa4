// Stopping a run from outside: SIGINT (Ctrl-C) and SIGTERM only record that they arrived; the
// simulator's step loop polls the record between steps and ends the run with a RunStopped, so
// that the trace, the summary, the checkpoint and the recording are left as after an error
// (whole, up to the last good step) instead of being cut off wherever the signal struck.
#pragma once

namespace dyson::runtime::simulation {

// Installs the handlers of SIGINT and SIGTERM (the simulator's main does, once). Each handler
// records its signal and restores the default action, so that a second Ctrl-C kills a run that
// does not stop (the trace's rows then stay in its .partial file). System calls it interrupts
// restart (SA_RESTART).
void install_stop_handlers();

// The signal that asked the run to stop, 0 while none has. Async-signal-safe, allocates nothing:
// the step loop calls it every step.
int stop_requested();

// What a handler does (tests call it without a signal), and its undoing.
void request_stop(int signal);
void clear_stop_request();

// "SIGINT", "SIGTERM", else "a signal".
const char* signal_name(int signal);

}  // namespace dyson::runtime::simulation
