#pragma once
// Ctrl-C for `kvp execute`: the first SIGINT/SIGTERM asks the command to cancel its request and
// wait for CANCELED (as `ros2 action send_goal` does); the second leaves at once (exit 130).

namespace kvp::client::cli {

/// Installs the handlers (process-wide; once is enough). Not thread-safe against a concurrent
/// install; the handler itself only touches an atomic counter and _exit.
void install_interrupt_handlers();
/// Signals received since install_interrupt_handlers() (0, or 1 once asked to cancel).
int interrupts();
/// Restores the default handlers.
void remove_interrupt_handlers();

}  // namespace kvp::client::cli
