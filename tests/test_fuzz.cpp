// Fuzzing the scene reader and the run: a fixed-seed sample of 200 mutations of the
// shipped scenes (a byte changed, a line dropped or doubled, a number swapped for an
// extreme, a value's type changed), each run by the built fsiv as a child process for at
// most two steps. Every case must end by itself within its time limit with an exit code
// fsiv documents (0 to 3), never by a signal; and a rejected case (exit 2) must leave no
// file behind. The seed is fixed, so a failure names a case that reproduces.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "catch.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int cases = 200;
constexpr double case_limit_s = 60;  // far above the slowest case here (a few seconds)

/// One mutation of `text`, drawn from `rng`; `what` says which, for the failure message.
std::string mutate(std::string text, std::mt19937& rng, std::string& what) {
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  std::vector<std::string> lines;
  {
    std::stringstream s(text);
    for (std::string l; std::getline(s, l);) lines.push_back(l);
  }
  auto joined = [&] {
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
  };
  static const std::vector<std::string> extremes{"0",    "-1",     "1e308", "-1e308", "1e-308", "nan",   "inf",
                                                 "-inf", "123456789", "0.5", "2",      "-0.0",   "99999", "1e9"};
  static const std::vector<std::string> odd_values{"\"x\"", "[1, 2]", "{ a = 1 }", "true", "\"\"", "1979-05-27"};
  switch (pick(5)) {
    case 0: {  // a byte
      const size_t at = pick(text.size());
      static const std::string bytes = "=[]{}\"'#,.\n\t 0-9ez";
      const char c = bytes[pick(bytes.size())];
      what = "byte " + std::to_string(at) + " -> '" + std::string(1, c) + "'";
      text[at] = c;
      return text;
    }
    case 1: {  // a line dropped
      const size_t at = pick(lines.size());
      what = "line " + std::to_string(at + 1) + " dropped: " + lines[at];
      lines.erase(lines.begin() + static_cast<long>(at));
      return joined();
    }
    case 2: {  // a line doubled
      const size_t at = pick(lines.size());
      what = "line " + std::to_string(at + 1) + " doubled: " + lines[at];
      lines.insert(lines.begin() + static_cast<long>(at), lines[at]);
      return joined();
    }
    default: {  // a number swapped for an extreme, or a value for another type
      static const std::regex number(R"((=\s*\[?\s*|,\s*)(-?[0-9][0-9._eE+-]*))");
      std::vector<std::pair<size_t, size_t>> spans;
      for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it)
        spans.emplace_back(static_cast<size_t>(it->position(2)), static_cast<size_t>(it->length(2)));
      if (spans.empty()) return mutate(text, rng, what);
      const auto [at, length] = spans[pick(spans.size())];
      const bool extreme = pick(2) == 0;
      const std::string by = extreme ? extremes[pick(extremes.size())] : odd_values[pick(odd_values.size())];
      what = "'" + text.substr(at, length) + "' at byte " + std::to_string(at) + " -> " + by;
      return text.substr(0, at) + by + text.substr(at + length);
    }
  }
}

}  // namespace

TEST_CASE("Fuzz: 200 mutated scenes end with a documented exit code, and a rejected one leaves no file") {
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(fs::path(FSIV_SOURCE_DIR) / "data" / "scenes"))
    if (e.path().extension() == ".toml") scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  REQUIRE(scenes.size() >= 10);
  std::mt19937 rng(20261220);
  const std::string dir = fsiv::test::scratch_dir("fuzz");
  int rejected = 0, ran = 0;
  for (int k = 0; k < cases; ++k) {
    const fs::path& scene = scenes[std::uniform_int_distribution<size_t>(0, scenes.size() - 1)(rng)];
    std::string what;
    const std::string text = mutate(fsiv::test::file_text(scene), rng, what);
    const std::string case_dir = dir + "/" + std::to_string(k);
    fs::create_directories(case_dir);
    const std::string file = case_dir + "/scene.toml";
    std::ofstream(file) << text;
    const std::string log = dir + "/" + std::to_string(k) + ".log";
    const pid_t pid = fsiv::test::spawn_fsiv(
        {"run", file, "--out", case_dir + "/run.h5", "--set", "time.max_steps=2", "--threads", "1", "--quiet"}, log);
    const std::optional<int> status = fsiv::test::wait_for_exit(pid, case_limit_s);
    INFO("case " << k << ": " << scene.filename().string() << ", " << what << "\n" << fsiv::test::file_text(log));
    REQUIRE(status);  // not a hang
    REQUIRE_FALSE(WIFSIGNALED(*status));
    REQUIRE(WIFEXITED(*status));
    const int code = WEXITSTATUS(*status);
    CHECK(code <= 3);  // 0 to 3: a write failure (4) or memory (5) would be the machine's, not the scene's
    if (code == 2) {
      ++rejected;
      std::vector<std::string> left;
      for (const auto& e : fs::directory_iterator(case_dir)) left.push_back(e.path().filename().string());
      CHECK(left == std::vector<std::string>{"scene.toml"});
    } else {
      ++ran;
    }
    fs::remove_all(case_dir);
  }
  std::printf("fuzz: %d cases, %d rejected (exit 2), %d ran\n", cases, rejected, ran);
  CHECK(rejected > cases / 4);  // the mutations do reach the checks
  CHECK(ran > 0);
}
