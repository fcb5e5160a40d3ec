#include "client/cli/interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace kvp::client::cli {
namespace {

std::atomic<int> received{0};

void on_signal(int) {
  if (received.fetch_add(1) >= 1) _exit(130);  // the second Ctrl-C: leave now
}

}  // namespace

void install_interrupt_handlers() {
  received = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupts() { return received.load(); }

void remove_interrupt_handlers() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace kvp::client::cli
