#include "stop_request.hpp"

#include <atomic>
#include <csignal>

namespace fsiv {

namespace {

std::atomic<int> requested{0};
constexpr int max_children = 256;
std::atomic<pid_t> children[max_children];

static_assert(std::atomic<int>::is_always_lock_free && std::atomic<pid_t>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

extern "C" void on_stop_signal(int sig) {
  int expected = 0;
  if (requested.compare_exchange_strong(expected, sig)) return;
  // A second signal: end now, and the children with us (kill and raise are
  // async-signal-safe).
  for (auto& c : children)
    if (pid_t pid = c.load(); pid > 0) kill(pid, SIGKILL);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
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
