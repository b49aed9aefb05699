#include "process_pool.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

#include "stop_request.hpp"

extern char** environ;

namespace fsiv {

std::string self_executable() {
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the fsiv executable (/proc/self/exe)");
  return std::string(buf, static_cast<size_t>(n));
}

std::vector<JobResult> run_jobs(const std::vector<Job>& jobs, int parallel) {
  using Clock = std::chrono::steady_clock;
  std::vector<JobResult> results(jobs.size());
  std::map<pid_t, std::pair<size_t, Clock::time_point>> running;
  size_t next = 0;
  auto start = [&](size_t k) {
    const Job& job = jobs[k];
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!job.stdout_path.empty())
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
    if (!job.stderr_path.empty())
      posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, job.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
    // A process group of its own: a Ctrl-C on the terminal reaches the child only
    // through this pool, once (stop_request.hpp). No signal blocked: this process
    // blocks SIGINT and SIGTERM, and a mask is inherited.
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
    posix_spawnattr_setpgroup(&attributes, 0);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attributes, &none);
    std::vector<char*> argv;
    for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    int rc = posix_spawnp(&pid, argv[0], &actions, &attributes, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (rc != 0) throw std::runtime_error("cannot start " + job.argv[0] + ": " + std::strerror(rc));
    register_child(pid);
    running[pid] = {k, Clock::now()};
  };
  int forwarded = 0;
  while ((next < jobs.size() && !stop_signal()) || !running.empty()) {
    if (!stop_signal())
      while (next < jobs.size() && static_cast<int>(running.size()) < std::max(1, parallel)) start(next++);
    if (int sig = stop_signal(); sig && !forwarded) {  // stop the children after their step, and wait
      for (const auto& [pid, job] : running) kill(pid, sig);
      forwarded = sig;
    }
    int status = 0;
    pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid == 0) {  // none has finished: look at the stop request again shortly
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waiting for a child process: ") + std::strerror(errno));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    unregister_child(pid);
    JobResult& r = results[it->second.first];
    r.wall_s = std::chrono::duration<double>(Clock::now() - it->second.second).count();
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    running.erase(it);
  }
  if (int sig = stop_signal()) throw StopRequested{sig};
  return results;
}

}  // namespace fsiv
