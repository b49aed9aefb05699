// fsiv sample: field values along a grid line from a run file.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "cli_commands.hpp"
#include "run_file.hpp"

namespace fsiv {

namespace {

struct SampleArgs {
  std::string file, field = "u", line;
  std::optional<double> time;  ///< none: the last snapshot
  bool json = false, csv = false;
};

int sample(const SampleArgs& a) {
  try {
    RunFile run(a.file);
    GridLine line = parse_grid_line(a.line);
    if (a.time && !std::isfinite(*a.time)) throw std::invalid_argument("--time must be a finite number");
    // The snapshot nearest the time asked for (a time before the first is nearest the first).
    int k = a.time ? run.snapshot_nearest(*a.time) : run.snapshot_at(-1);
    StoredField f = run.field(k, a.field);
    auto points = sample_line(run.grid(), f.location, f.ni, f.nj, f.values, line);
    if (a.json) {
      nlohmann::json j{{"field", a.field}, {"time", run.snapshot_time(k)}, {"points", nlohmann::json::array()}};
      for (const auto& p : points) j["points"].push_back({p.x, p.y, p.value});
      std::cout << j.dump() << "\n";
    } else {
      if (!a.csv) std::cout << fmt::format("# {} at t = {:.9g} along {}\n", a.field, run.snapshot_time(k), a.line);
      std::cout << "x,y," << a.field << "\n";
      for (const auto& p : points) std::cout << fmt::format("{:.17g},{:.17g},{:.17g}\n", p.x, p.y, p.value);
    }
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  return exit_ok;
}

}  // namespace

CommandRunner add_sample_command(CLI::App& app) {
  auto a = std::make_shared<SampleArgs>();
  CLI::App* c = app.add_subcommand("sample", "Print a field along a grid line from a run file");
  c->add_option("run", a->file, "Run file written by fsiv run")->required()->check(CLI::ExistingFile);
  c->add_option("--field", a->field, "u, v or p")->check(CLI::IsMember({"u", "v", "p"}));
  c->add_option("--line", a->line, "x=VALUE or y=VALUE (r=, z= when axisymmetric)")->required();
  c->add_option("--time", a->time, "The snapshot nearest this time (default: the last); the output names its time");
  auto* j = c->add_flag("--json", a->json, "JSON: {\"field\", \"time\", \"points\": [[x, y, value], ...]}");
  auto* s = c->add_flag("--csv", a->csv, "CSV without the comment line");
  j->excludes(s);
  c->footer("Points are the field's own points along the line, interpolated linearly across it.");
  return [a] { return sample(*a); };
}

}  // namespace fsiv
