#include "study_runs.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "cli.hpp"
#include "hdf5_file.hpp"
#include "parallel.hpp"
#include "process_pool.hpp"
#include "run_writer.hpp"
#include "stop_request.hpp"
#include "write_error.hpp"

namespace fsiv {

int default_jobs() {
  unsigned cores = std::thread::hardware_concurrency();
  return cores >= 2 ? 2 : 1;
}

std::string fsiv_executable() {
  const char* env = std::getenv("FSIV_EXECUTABLE");
  return env && *env ? std::string(env) : self_executable();
}

namespace {

std::string stem_of(const RunRequest& r) { return r.out.substr(0, r.out.rfind(".h5")); }

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Moves a run's log and JSON summary from this command's own names to STEM.log and
/// STEM.run.json, beside its file.
void move_into_place(const Job& job, const std::string& stem) {
  std::error_code ec;
  std::filesystem::rename(job.stdout_path, stem + ".run.json", ec);
  std::filesystem::rename(job.stderr_path, stem + ".log", ec);
}

/// The deepest folder that holds every request's run file (the command's output folder).
std::string common_folder(const std::vector<RunRequest>& requests) {
  namespace fs = std::filesystem;
  fs::path common = fs::absolute(requests.front().out).parent_path();
  for (const RunRequest& r : requests) {
    const fs::path p = fs::absolute(r.out).parent_path();
    fs::path shared;
    for (auto a = common.begin(), b = p.begin(); a != common.end() && b != p.end() && *a == *b; ++a, ++b) shared /= *a;
    common = shared;
  }
  return common.string();
}

/// Writes the scene a Slurm task runs, request.scene with its overrides and back-end as
/// fsiv resolved them, to `path` (reference files by absolute path: the copy sits in the
/// output folder), so that a task reads nothing but the output folder and fsiv.
void write_resolved_scene(const RunRequest& r, const std::string& path) {
  std::vector<std::string> sets = r.sets;
  if (!r.backend.empty()) sets.push_back("solid.backend=" + r.backend);
  const Scene sc = load_scene(r.scene, sets);
  toml::table root = toml::parse(sc.resolved);
  if (toml::array* refs = root["reference"].as_array())
    for (size_t k = 0; k < refs->size() && k < sc.references.size(); ++k)
      if (toml::table* t = (*refs)[k].as_table())
        t->insert_or_assign("file", std::filesystem::absolute(sc.references[k].file).lexically_normal().string());
  std::ostringstream out;
  out << "# " << r.scene << " with its overrides, as its Slurm task runs it\n" << root << "\n";
  write_file(path, out.str());
}

}  // namespace

std::optional<RunOutcome> reusable_run(const RunRequest& r, const std::string& exe) {
  namespace fs = std::filesystem;
  const std::string summary = stem_of(r) + ".run.json";
  std::error_code ec;
  if (!fs::exists(r.out, ec) || !fs::exists(summary, ec)) return std::nullopt;
  const auto built = fs::last_write_time(exe, ec);
  if (ec || !(fs::last_write_time(r.out, ec) > built) || ec) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(text_of(summary));
    if (j.at("status") != "completed") return std::nullopt;
    for (const auto& ref : j.at("references"))
      if (!ref.at("ok").get<bool>()) return std::nullopt;
    std::vector<std::string> sets = r.sets;
    if (!r.backend.empty()) sets.push_back("solid.backend=" + r.backend);
    const std::string resolved = load_scene(r.scene, sets).resolved;
    Hdf5File f(r.out, Hdf5File::Mode::read);
    if (f.root().string_attribute("status") != "completed" || f.root().read_text("scene") != resolved)
      return std::nullopt;
    RunOutcome o;
    o.exit_code = 0;
    o.wall_s = f.root().double_attribute("wall_s");
    o.log = text_of(stem_of(r) + ".log");
    o.reused = true;
    return o;
  } catch (const std::exception&) {  // unreadable, or a scene that no longer loads: run it
    return std::nullopt;
  }
}

std::vector<RunOutcome> run_requests(const std::vector<RunRequest>& all, const RunPolicy& policy) {
  const std::string exe = fsiv_executable();
  std::vector<RunOutcome> out(all.size());
  std::vector<RunRequest> requests;
  std::vector<size_t> made_at;
  for (size_t k = 0; k < all.size(); ++k) {
    std::optional<RunOutcome> before = policy.reuse ? reusable_run(all[k], exe) : std::nullopt;
    if (before) {
      out[k] = *before;
    } else {
      requests.push_back(all[k]);
      made_at.push_back(k);
    }
  }
  // The cores are shared among the runs at once.
  const int jobs = policy.jobs;
  const int at_once = std::max(1, std::min(jobs, static_cast<int>(requests.size())));
  const std::string threads =
      std::to_string(policy.slurm ? policy.slurm->cpus_per_task : std::max(1, available_cores() / at_once));
  std::vector<Job> work;
  for (const RunRequest& r : requests) {
    Job j;
    std::string stem = stem_of(r);
    if (policy.slurm) {  // the task reads its resolved scene from the output folder
      write_resolved_scene(r, stem + ".scene.toml");
      j.argv = {exe, "run", stem + ".scene.toml", "--out", r.out, "--json", "--threads", threads};
    } else {
      j.argv = {exe, "run", r.scene, "--out", r.out, "--json", "--threads", threads};
      if (!r.backend.empty()) j.argv.insert(j.argv.end(), {"--solid", r.backend});
      for (const auto& s : r.sets) j.argv.insert(j.argv.end(), {"--set", s});
    }
    // Written under this command's own names, and moved into place once the run is over:
    // a second command refused the same run must not truncate the first one's.
    // A Slurm task writes them in place: it may outlive this command (--no-wait).
    const std::string mine = policy.slurm ? std::string() : "." + std::to_string(getpid());
    j.stdout_path = stem + ".run.json" + mine;
    j.stderr_path = stem + ".log" + mine;
    work.push_back(j);
  }
  std::vector<JobResult> res;
  try {
    if (work.empty()) {
    } else if (policy.slurm) {
      res = run_jobs_slurm(work, *policy.slurm, common_folder(requests) + "/slurm");
    } else {
      res = run_jobs(work, jobs);
    }
  } catch (const StopRequested&) {
    // The runs stopped with their state in their files: their logs go beside them too
    // (not those of a run refused because another command writes it).
    for (size_t m = 0; m < work.size(); ++m) {
      std::error_code ec;
      if (std::filesystem::exists(work[m].stderr_path, ec) &&
          text_of(work[m].stderr_path).find(run_locked_phrase) == std::string::npos)
        move_into_place(work[m], stem_of(requests[m]));
    }
    throw;
  }
  // A run refused because another command was writing the same file (two gate commands
  // on one folder): wait until that writer is done, then take its run if it completed
  // (reusable_run), or make it here after all (also when the other command has not yet
  // moved the run's JSON summary into place: its batch is still going). A stop signal
  // ends the wait as it ends the children.
  std::vector<bool> taken(requests.size(), false);
  for (size_t m = 0; m < requests.size(); ++m) {
    if (res[m].exit_code != exit_bad_input || text_of(work[m].stderr_path).find(run_locked_phrase) == std::string::npos)
      continue;
    while (run_writer_of(requests[m].out) != 0) {
      if (int sig = stop_signal()) throw StopRequested{sig};
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (std::optional<RunOutcome> theirs = reusable_run(requests[m], exe)) {
      out[made_at[m]] = *theirs;
      taken[m] = true;
    } else {
      res[m] = run_jobs({work[m]}, 1).front();
    }
  }
  for (size_t m = 0; m < requests.size(); ++m) {
    const std::string stem = stem_of(requests[m]);
    std::error_code ec;
    if (taken[m]) {
      std::filesystem::remove(work[m].stdout_path, ec);
      std::filesystem::remove(work[m].stderr_path, ec);
      continue;
    }
    move_into_place(work[m], stem);
    RunOutcome& o = out[made_at[m]];
    o.exit_code = res[m].exit_code;
    o.log = text_of(stem + ".log");
    try {
      Hdf5File f(requests[m].out, Hdf5File::Mode::read);
      o.wall_s = f.root().double_attribute("wall_s");
    } catch (const std::exception&) {
      o.wall_s = 0;
    }
  }
  return out;
}

std::vector<RunRequest> pair_requests(const std::string& scene, const std::vector<std::string>& sets,
                                      const std::string& dir) {
  std::vector<RunRequest> pair;
  for (size_t k = 0; k < 2; ++k) {
    const std::string& name = solid_backends().at(k).name();
    pair.push_back({scene, name, dir + "/" + name + ".h5", sets});
  }
  return pair;
}

std::string run_key(const RunRequest& r) {
  std::string key = r.scene + "|" + r.backend;
  for (const std::string& s : r.sets) key += "|" + s;
  return key;
}

std::vector<RunOutcome> cached_runs(std::vector<RunRequest>& requests, const RunPolicy& policy, RunCache* cache) {
  std::vector<RunOutcome> out(requests.size());
  std::vector<RunRequest> missing;
  std::vector<size_t> missing_at;
  for (size_t k = 0; k < requests.size(); ++k) {
    auto done = cache ? cache->find(run_key(requests[k])) : RunCache::iterator{};
    if (cache && done != cache->end()) {
      requests[k].out = done->second.first;
      out[k] = done->second.second;
    } else {
      missing.push_back(requests[k]);
      missing_at.push_back(k);
    }
  }
  std::vector<RunOutcome> made = run_requests(missing, policy);
  for (size_t m = 0; m < missing.size(); ++m) {
    out[missing_at[m]] = made[m];
    if (cache) (*cache)[run_key(missing[m])] = {missing[m].out, made[m]};
  }
  return out;
}

std::vector<RunRequest> ladder_requests(const std::string& scene, const std::vector<std::string>& sets,
                                       const std::vector<std::string>& backends, const std::vector<LadderLevel>& levels,
                                       double time, const std::string& dir) {
  std::vector<RunRequest> requests;
  for (const auto& backend : backends)
    for (const LadderLevel& l : levels) {
      RunRequest r{scene, backend, dir + "/" + backend + "_" + l.label + ".h5", sets};
      r.sets.insert(r.sets.end(), l.sets.begin(), l.sets.end());
      if (time > 0) r.sets.push_back("time.end=" + std::to_string(time));
      r.sets.push_back("output.interval=0");
      requests.push_back(r);
    }
  return requests;
}

double estimated_work(const RunRequest& r) {
  try {
    const Scene sc = load_scene(r.scene, r.sets);
    const double nx = sc.grid.nx, ny = sc.grid.ny;
    return nx * ny * std::max(nx, ny) * std::max(0.0, sc.t_end - sc.t_start);
  } catch (const std::exception&) {  // the run reports it
    return 0.0;
  }
}

}  // namespace fsiv
