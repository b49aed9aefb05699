#include "slurm_launcher.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "stop_request.hpp"

namespace fsiv {

std::string RunsSubmitted::message() const {
  return fmt::format("submitted Slurm job {} ({} tasks); `fsiv collect {}` or the same command again finishes it "
                     "from the files",
                     job, tasks, dir);
}

namespace {

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Standard output of a shell command, and its exit status.
std::pair<std::string, int> captured(const std::string& command) {
  std::string out;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return {"", -1};
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = pclose(p);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

/// The tasks ("JOB_K") squeue still lists for these job ids; none when it no longer knows
/// them, nullopt when it could not answer (the controller busy: ask again).
std::optional<std::set<std::string>> queued(const std::set<std::string>& jobs) {
  std::string ids;
  for (const auto& j : jobs) ids += (ids.empty() ? "" : ",") + j;
  std::set<std::string> q;
  const auto [text, rc] = captured("squeue -h -r -o '%A %F_%K' -j " + ids);
  if (rc != 0) {
    if (text.find("Invalid job id") != std::string::npos) return q;
    return std::nullopt;
  }
  std::istringstream in(text);
  for (std::string id, task; in >> id >> task;) q.insert(task);
  return q;
}

std::string state_of(const std::string& task) {
  const auto [text, rc] = captured("scontrol -o show job " + task);
  const auto at = text.find("JobState=");
  if (rc != 0 || at == std::string::npos) return "unknown (no longer known to Slurm)";
  return text.substr(at + 9, text.find(' ', at) - at - 9);
}

struct Task {
  std::string id;  ///< "JOB_K"
  std::string exit_file, log;
};

}  // namespace

std::vector<JobResult> run_jobs_slurm(const std::vector<Job>& jobs, const SlurmOptions& o, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const std::string record = dir + "/submitted.txt";  // JOB_K<TAB>stdout path, per task
  std::map<std::string, std::string> earlier;          // stdout path -> JOB_K
  std::set<std::string> earlier_jobs;
  {
    std::ifstream in(record);
    for (std::string line; std::getline(in, line);) {  // a path may hold spaces, not tabs
      const auto tab = line.find('\t');
      if (tab == std::string::npos) continue;
      const std::string id = line.substr(0, tab);
      earlier[line.substr(tab + 1)] = id;
      earlier_jobs.insert(id.substr(0, id.find('_')));
    }
  }
  std::set<std::string> still;
  if (!earlier_jobs.empty()) {
    std::optional<std::set<std::string>> q = queued(earlier_jobs);
    if (!q) throw std::runtime_error("squeue did not answer about the earlier submission's jobs");
    still = *q;
  }
  std::vector<Task> tasks(jobs.size());
  std::vector<size_t> submit;
  for (size_t k = 0; k < jobs.size(); ++k) {
    auto e = earlier.find(jobs[k].stdout_path);
    if (e != earlier.end() && still.count(e->second)) {
      tasks[k].id = e->second;
    } else {
      submit.push_back(k);
    }
    tasks[k].exit_file = jobs[k].stdout_path + ".exit";
    tasks[k].log = jobs[k].stderr_path;
  }
  std::string job_id;
  if (!submit.empty()) {
    const std::string stamp = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
    for (size_t m = 0; m < submit.size(); ++m) {
      const Job& j = jobs[submit[m]];
      std::ofstream s(fmt::format("{}/task-{}-{}.sh", dir, stamp, m));
      std::string line;
      for (const auto& a : j.argv) line += quoted(a) + " ";
      s << "#!/bin/bash\n" << line << "> " << quoted(j.stdout_path) << " 2> " << quoted(j.stderr_path) << "\n"
        << "echo $? > " << quoted(tasks[submit[m]].exit_file) << "\n";
      fs::remove(tasks[submit[m]].exit_file);
    }
    const std::string array = fmt::format("{}/array-{}.sh", dir, stamp);
    std::ofstream(array) << "#!/bin/bash\nexec bash " << quoted(dir + "/task-" + stamp + "-") << "\"$SLURM_ARRAY_TASK_ID\".sh\n";
    std::string cmd = fmt::format("sbatch --parsable --job-name=fsiv --array=0-{} --cpus-per-task={} --output={}",
                                  submit.size() - 1, o.cpus_per_task, quoted(dir + "/slurm-%A_%a.out"));
    if (!o.partition.empty()) cmd += " --partition=" + quoted(o.partition);
    if (!o.time.empty()) cmd += " --time=" + quoted(o.time);
    if (!o.mem.empty()) cmd += " --mem=" + quoted(o.mem);
    const auto [text, rc] = captured(cmd + " " + quoted(array));
    job_id = text.substr(0, text.find_first_of(";\n"));
    if (rc != 0 || job_id.empty() || job_id.find_first_not_of("0123456789") != std::string::npos)
      throw std::runtime_error("sbatch failed (exit " + std::to_string(rc) + "): " + text);
    std::ofstream out(record, std::ios::app);
    for (size_t m = 0; m < submit.size(); ++m) {
      tasks[submit[m]].id = job_id + "_" + std::to_string(m);
      out << tasks[submit[m]].id << "\t" << jobs[submit[m]].stdout_path << "\n";
    }
    if (!o.wait) throw RunsSubmitted{job_id, submit.size(), fs::path(dir).parent_path().string()};
  }
  std::set<std::string> ids;
  for (const Task& t : tasks) ids.insert(t.id.substr(0, t.id.find('_')));
  std::vector<JobResult> res(jobs.size());
  std::vector<bool> done(jobs.size(), false);
  const auto start = std::chrono::steady_clock::now();
  for (size_t left = jobs.size(); left > 0;) {
    if (int sig = stop_signal()) {
      for (const auto& id : ids) captured("scancel " + id);
      throw StopRequested{sig};
    }
    const std::optional<std::set<std::string>> listed = queued(ids);
    if (!listed) {
      std::this_thread::sleep_for(std::chrono::seconds(2));
      continue;
    }
    const std::set<std::string>& q = *listed;
    for (size_t k = 0; k < jobs.size(); ++k) {
      if (done[k]) continue;
      std::ifstream e(tasks[k].exit_file);
      int code = 0;
      if (e >> code) {
        res[k].exit_code = code;
      } else if (!q.count(tasks[k].id)) {
        std::ifstream again(tasks[k].exit_file);  // it may have ended between the two looks
        if (again >> code) {
          res[k].exit_code = code;
        } else {
          res[k].exit_code = 128 + 9;
          std::ofstream(tasks[k].log, std::ios::app)
              << "slurm: task " << tasks[k].id << " ended " << state_of(tasks[k].id) << " without an exit code\n";
        }
      } else {
        continue;
      }
      res[k].wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      done[k] = true;
      --left;
    }
    if (left > 0) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  return res;
}

}  // namespace fsiv
