// `openkrash run` (issue 15): SIGINT/SIGTERM exit 130 and leave nothing,
// -o never names its own input, a missing output directory is bad input.
#include <catch2/catch.hpp>

#include "sweep_test_util.h"

namespace openkrash {
namespace {

using namespace sweep_test;

fs::path Scratch(const std::string& name) { return sweep_test::Scratch("run_command", name); }

// A copy of section-drop that runs for 20 s of simulated time: long enough
// to be stopped part-way, small enough to be allowed.
std::string LongModel(const fs::path& dir) {
  std::string text = ReadAll(std::string(OPENKRASH_SOURCE_DIR) + "/cases/section-drop.json");
  const size_t at = text.find("\"t_end\": 0.1");
  REQUIRE(at != std::string::npos);
  text.replace(at, 12, "\"t_end\": 20");
  const fs::path path = dir / "long.json";
  std::ofstream(path) << text;
  return path.string();
}

TEST_CASE("SIGINT and SIGTERM stop a run with exit 130 and leave no file and no temporary", "[run][signal]") {
  for (int sig : {SIGINT, SIGTERM}) {
    const fs::path dir = Scratch("signal_" + std::to_string(sig));
    const std::string model = LongModel(dir);
    const fs::path out = dir / "a.h5";
    const fs::path log = dir / "log.txt";
    const pid_t pid = Spawn({"run", model, "-o", out.string()}, log);
    // Part-way: the run has printed its estimate and is stepping (20 s of
    // model time take minutes). The file is built in memory and written at
    // the end (docs/results-format.md), so no temporary exists yet.
    for (int i = 0; i < 3000 && ReadAll(log).find("estimate") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    REQUIRE(ReadAll(log).find("estimate") != std::string::npos);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, sig);
    CHECK(WaitExit(pid) == 130);
    CHECK(ReadAll(log).find("interrupted at t = ") != std::string::npos);
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      INFO(name);
      CHECK(name.find("a.h5") == std::string::npos);  // neither a.h5 nor a.h5.tmp-*
    }
  }
}

TEST_CASE("a run refuses an -o that names its own model file and leaves the model as it was", "[run][input]") {
  const fs::path dir = Scratch("self");
  const std::string model = (dir / "m.json").string();
  fs::copy_file(std::string(OPENKRASH_SOURCE_DIR) + "/cases/drop-linear.json", model);
  const std::string before = ReadAll(model);
  const fs::path log = dir / "log.txt";
  CHECK(Run({"run", model, "-o", model}, log) == 2);
  CHECK(ReadAll(log).find(model + ": is the model file itself") != std::string::npos);
  CHECK(ReadAll(model) == before);
  // The same file by another name.
  CHECK(Run({"run", model, "-o", (dir / "." / "m.json").string()}, log) == 2);
  CHECK(ReadAll(model) == before);
}

TEST_CASE("an output directory that does not exist is exit 2 with a message, not exit 1", "[run][input]") {
  const fs::path dir = Scratch("nodir");
  const fs::path log = dir / "log.txt";
  const std::string out = (dir / "missing" / "a.h5").string();
  CHECK(Run({"run", std::string(OPENKRASH_SOURCE_DIR) + "/cases/drop-linear.json", "-o", out}, log) == 2);
  CHECK(ReadAll(log).find(out + ": the directory \"" + (dir / "missing").string() + "\" does not exist") !=
        std::string::npos);
  CHECK(Run({"run", std::string(OPENKRASH_SOURCE_DIR) + "/cases/drop-linear.json", "-o", dir.string()}, log) == 2);
  CHECK(ReadAll(log).find(": is a directory") != std::string::npos);
}

TEST_CASE("every command's help has an example and the exit codes", "[cli][help]") {
  const fs::path dir = Scratch("help");
  for (const char* cmd : {"run", "check", "sweep", "envelope", "query"}) {
    const fs::path log = dir / (std::string(cmd) + ".txt");
    CHECK(Run({cmd, "--help"}, log) == 0);
    const std::string help = ReadAll(log);
    INFO(cmd);
    CHECK(help.find("Examples:\n  openkrash " + std::string(cmd)) != std::string::npos);
    CHECK(help.find("130  interrupted") != std::string::npos);
    CHECK(help.find("2    bad input") != std::string::npos);
  }
}

}  // namespace
}  // namespace openkrash
