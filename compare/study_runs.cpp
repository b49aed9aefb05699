#include "study_runs.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "hdf5_file.hpp"
#include "parallel.hpp"
#include "process_pool.hpp"

namespace fsiv {

int default_jobs() {
  unsigned cores = std::thread::hardware_concurrency();
  return cores >= 2 ? 2 : 1;
}

std::string fsiv_executable() {
  const char* env = std::getenv("FSIV_EXECUTABLE");
  return env && *env ? std::string(env) : self_executable();
}

std::vector<RunOutcome> run_requests(const std::vector<RunRequest>& requests, int jobs) {
  const std::string exe = fsiv_executable();
  // The cores are shared among the runs at once.
  const int at_once = std::max(1, std::min(jobs, static_cast<int>(requests.size())));
  const std::string threads = std::to_string(std::max(1, available_cores() / at_once));
  std::vector<Job> work;
  for (const RunRequest& r : requests) {
    Job j;
    std::string stem = r.out.substr(0, r.out.rfind(".h5"));
    j.argv = {exe, "run", r.scene, "--out", r.out, "--json", "--threads", threads};
    if (!r.backend.empty()) j.argv.insert(j.argv.end(), {"--solid", r.backend});
    for (const auto& s : r.sets) j.argv.insert(j.argv.end(), {"--set", s});
    j.stdout_path = stem + ".run.json";
    j.stderr_path = stem + ".log";
    work.push_back(j);
  }
  std::vector<JobResult> res = run_jobs(work, jobs);
  std::vector<RunOutcome> out(requests.size());
  for (size_t k = 0; k < requests.size(); ++k) {
    out[k].exit_code = res[k].exit_code;
    std::ifstream log(work[k].stderr_path);
    std::ostringstream text;
    text << log.rdbuf();
    out[k].log = text.str();
    try {
      Hdf5File f(requests[k].out, Hdf5File::Mode::read);
      out[k].wall_s = f.root().double_attribute("wall_s");
    } catch (const std::exception&) {
      out[k].wall_s = 0;
    }
  }
  return out;
}

std::string run_key(const RunRequest& r) {
  std::string key = r.scene + "|" + r.backend;
  for (const std::string& s : r.sets) key += "|" + s;
  return key;
}

std::vector<LadderStudy> run_ladders(const std::string& scene, const std::vector<std::string>& sets,
                                     const std::vector<std::string>& backends, const std::vector<int>& cells,
                                     const std::string& line, const std::string& norm, double time,
                                     const std::string& dir, int jobs, RunCache* cache) {
  Scene base = load_scene(scene, sets);
  std::vector<LadderLevel> levels = ladder_levels(base, cells);
  std::vector<RunRequest> requests;
  for (const auto& backend : backends)
    for (const LadderLevel& l : levels) {
      RunRequest r{scene, backend, dir + "/" + backend + "_" + std::to_string(l.cells) + ".h5", sets};
      r.sets.insert(r.sets.end(), l.sets.begin(), l.sets.end());
      if (time > 0) r.sets.push_back("time.end=" + std::to_string(time));
      r.sets.push_back("output.interval=0");
      requests.push_back(r);
    }
  std::vector<RunOutcome> outcomes(requests.size());
  std::vector<RunRequest> missing;
  std::vector<size_t> missing_at;
  for (size_t k = 0; k < requests.size(); ++k) {
    auto done = cache ? cache->find(run_key(requests[k])) : RunCache::iterator{};
    if (cache && done != cache->end()) {
      requests[k].out = done->second.first;
      outcomes[k] = done->second.second;
    } else {
      missing.push_back(requests[k]);
      missing_at.push_back(k);
    }
  }
  std::vector<RunOutcome> made = run_requests(missing, jobs);
  for (size_t m = 0; m < missing.size(); ++m) {
    outcomes[missing_at[m]] = made[m];
    if (cache) (*cache)[run_key(missing[m])] = {missing[m].out, made[m]};
  }
  std::vector<LadderStudy> studies;
  for (size_t b = 0; b < backends.size(); ++b) {
    LadderStudy s;
    s.backend = backends[b];
    s.levels = levels;
    s.runs.assign(outcomes.begin() + static_cast<long>(b * levels.size()),
                  outcomes.begin() + static_cast<long>((b + 1) * levels.size()));
    for (size_t k = 0; k < levels.size(); ++k)
      if (s.runs[k].exit_code != 0) {
        s.failure = "the " + s.backend + " run at " + std::to_string(levels[k].cells) + " cells exited with " +
                    std::to_string(s.runs[k].exit_code) + ": " + s.runs[k].log;
        break;
      }
    if (s.failure.empty()) {
      const std::string& finest = requests[(b + 1) * levels.size() - 1].out;
      std::vector<double> h, e;
      for (size_t k = 0; k + 1 < levels.size(); ++k) {
        s.errors.push_back(line_error(requests[b * levels.size() + k].out, finest, line));
        h.push_back(levels[k].h);
        e.push_back(s.errors.back().get(norm));
      }
      try {
        s.orders = observed_orders(h, e);
      } catch (const std::invalid_argument& ex) {
        s.failure = ex.what();
      }
    }
    studies.push_back(std::move(s));
  }
  return studies;
}

}  // namespace fsiv
