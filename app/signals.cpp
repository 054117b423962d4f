#include "signals.h"

#include <unistd.h>

#include <csignal>
#include <ctime>

namespace tray {

namespace {
std::atomic<bool>* g_cancel = nullptr;
volatile std::sig_atomic_t g_signal = 0;

volatile std::sig_atomic_t g_first_second = 0;  // CLOCK_MONOTONIC seconds of the first signal

long monotonic_seconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe
  return long(t.tv_sec);
}

extern "C" void on_signal(int sig) {
  if (g_signal != 0) {
    // The second Ctrl-C stops at once. A SIGINT within a second or so of the first is the same
    // interruption delivered twice (timeout(1) signals both tray and its process group), and
    // must not throw away the samples being saved.
    if (sig == SIGINT && monotonic_seconds() - long(g_first_second) >= 2) _exit(130);
    return;
  }
  g_first_second = std::sig_atomic_t(monotonic_seconds());
  g_signal = sig;
  if (g_cancel) g_cancel->store(true);
  const char msg[] = "\ntray: interrupted; saving the samples so far (press Ctrl-C again to quit at once)\n";
  ssize_t ignored = write(2, msg, sizeof msg - 1);
  (void)ignored;
}
}  // namespace

void install_interrupt_handlers(std::atomic<bool>* cancel) {
  g_cancel = cancel;
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void remove_interrupt_handlers() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  g_cancel = nullptr;
}

int interrupt_signal() { return int(g_signal); }

}  // namespace tray
