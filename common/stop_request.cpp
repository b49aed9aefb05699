#include "stop_request.hpp"

#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <mutex>
#include <thread>

namespace fsiv {

namespace {

std::atomic<int> requested{0};
constexpr int max_children = 256;
std::atomic<pid_t> children[max_children];

static_assert(std::atomic<int>::is_always_lock_free && std::atomic<pid_t>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

/// A first signal is recorded. A second ends the process now, and the children with it,
/// by the signal itself with its default action. Only async-signal-safe calls: this
/// also runs as a handler.
void take_stop_signal(int sig) {
  int expected = 0;
  if (requested.compare_exchange_strong(expected, sig)) return;
  for (auto& c : children)
    if (pid_t pid = c.load(); pid > 0) kill(pid, SIGKILL);
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  sigaction(sig, &default_action, nullptr);
  sigset_t one;
  sigemptyset(&one);
  sigaddset(&one, sig);
  pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
  raise(sig);
  _exit(128 + sig);  // only if another handler took the signal in between
}

extern "C" void on_stop_signal(int sig) { take_stop_signal(sig); }

}  // namespace

void block_stop_signals() {
  const sigset_t set = stop_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

bool stop_signals_blocked() {
  sigset_t now;
  pthread_sigmask(SIG_BLOCK, nullptr, &now);
  return sigismember(&now, SIGINT) == 1 && sigismember(&now, SIGTERM) == 1;
}

void install_stop_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    // For a thread that does not block them (one a library started before the mask
    // was set): the same rule, as a handler.
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    block_stop_signals();
    std::thread([] {
      pthread_setname_np(pthread_self(), stop_thread_name);
      const sigset_t set = stop_signals();
      for (;;) {
        int sig = 0;
        if (sigwait(&set, &sig) == 0) take_stop_signal(sig);
      }
    }).detach();
  });
}

int stop_signal() { return requested.load(); }
void request_stop(int signal) { requested.store(signal); }
void clear_stop_request() { requested.store(0); }

void register_child(pid_t pid) {
  for (auto& c : children) {
    pid_t empty = 0;
    if (c.compare_exchange_strong(empty, pid)) return;
  }
}

void unregister_child(pid_t pid) {
  for (auto& c : children) {
    pid_t mine = pid;
    if (c.compare_exchange_strong(mine, 0)) return;
  }
}

}  // namespace fsiv
