#include "cli.hpp"

#include <iostream>
#include <sstream>
#include <map>
#include <new>

#include "cli_commands.hpp"
#include "cli_launcher.hpp"
#include "run_writer.hpp"
#include "stop_request.hpp"
#include "write_error.hpp"

namespace fsiv {

int cli_main(int argc, const char* const* argv) {
  CLI::App app{"fsiv: fluid-structure interaction verification (SLS and ZFM solid back-ends on one fluid solver)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("fsiv ") + fsiv_version());
  std::map<CLI::App*, CommandRunner> runners;
  auto add = [&](CommandRunner (*adder)(CLI::App&)) {
    size_t before = app.get_subcommands({}).size();
    CommandRunner r = adder(app);
    runners[app.get_subcommands({})[before]] = r;
  };
  add(add_run_command);
  add(add_sample_command);
  add(add_compare_command);
  add(add_pair_command);
  add(add_converge_command);
  add(add_gate_command);
  add(add_report_command);
  add(add_collect_command);
  app.footer(
      "Exit codes: 0 success, 1 a check failed, 2 bad input, 3 the simulation blew up, 4 an output could not be\n"
      "written (no space left, permission, quota), 5 out of memory, 130 or 143 stopped by SIGINT or SIGTERM (after\n"
      "the step in progress; a second signal stops at once).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_bad_input;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const RunsSubmitted& s) {
    save_submitted_command(s.dir, argc, argv);
    std::cout << s.message() << "\n";
    return exit_ok;
  } catch (const WriteError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_write_failed;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory (a bigger grid or scene than this machine holds; fsiv run --json reports "
                 "what a run needed)\n";
    return exit_out_of_memory;
  } catch (const StopRequested& stop) {
    std::cerr << "interrupted by signal " << stop.signal
              << ": each run in progress stopped after its current step and kept its state in its file\n";
    return exit_interrupted_base + stop.signal;
  }
  return exit_bad_input;
}

int cli_main(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"fsiv"};
  for (const auto& a : args) argv.push_back(a.c_str());
  return cli_main(static_cast<int>(argv.size()), argv.data());
}

}  // namespace fsiv
