#include "scheduler/run_writer.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "scheduler/h5file.h"
#include "scheduler/model_loader.h"

namespace fs = std::filesystem;
using namespace openkrash;

namespace {

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("openkrash_run_writer_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

// Every dataset under `group` (recursively), by path.
void Datasets(const h5::File& f, const std::string& group, std::vector<std::string>& out) {
  for (const h5::Entry& e : f.List(group)) {
    const std::string p = (group == "/" ? "" : group) + "/" + e.name;
    if (e.kind == h5::Kind::kGroup) Datasets(f, p, out);
    else if (e.kind == h5::Kind::kDataset) out.push_back(p);
  }
}

}  // namespace

TEST_CASE("a run built in memory and a run streamed to disk hold the same "
          "datasets, shapes, units and values bit for bit") {
  const Model m = LoadModelFile(std::string(OPENKRASH_SOURCE_DIR) + "/cases/section-drop.json");
  const fs::path mem = Scratch("memory.h5"), disk = Scratch("disk.h5");
  RunWriterOptions in_memory;
  RunWriterOptions streamed;
  streamed.in_memory_max_bytes = 0;  // every series streamed, chunk by chunk
  {
    H5RunWriter w(mem.string(), in_memory);
    RunSimulation(m, &w);
    REQUIRE(w.committed());
  }
  {
    H5RunWriter w(disk.string(), streamed);
    RunSimulation(m, &w);
    REQUIRE(w.committed());
  }
  const h5::File a = h5::File::OpenReadOnly(mem.string());
  const h5::File b = h5::File::OpenReadOnly(disk.string());
  std::vector<std::string> da, db;
  Datasets(a, "/", da);
  Datasets(b, "/", db);
  REQUIRE(da == db);
  CHECK(da.size() > 200);  // masses, beams, springs, energies, occupants
  size_t series = 0, mismatched = 0;
  for (const std::string& p : da) {
    INFO(p);
    if (p == "/provenance/model_json") continue;  // text
    const std::vector<std::string> attrs = a.ListAttrs(p);
    CHECK(attrs == b.ListAttrs(p));
    for (const std::string& name : attrs)
      if (name == "units" || name == "description")
        CHECK(a.ReadAttrString(p, name) == b.ReadAttrString(p, name));
    std::vector<double> va, vb;
    std::vector<hsize_t> sa, sb;
    a.ReadDoubles(p, va, sa);
    b.ReadDoubles(p, vb, sb);
    CHECK(sa == sb);
    REQUIRE(va.size() == vb.size());
    if (!sa.empty() && sa[0] > 100) ++series;
    if (std::memcmp(va.data(), vb.data(), 8 * va.size()) != 0) ++mismatched;
  }
  CHECK(series > 150);
  CHECK(mismatched == 0);
  fs::remove_all(mem.parent_path());
}

TEST_CASE("a mass whose id has a slash gets its own escaped group with the "
          "id as an attribute, beside a mass named like its first part") {
  const nlohmann::json doc = nlohmann::json::parse(R"({
    "schema": "openkrash.model/1", "name": "ids", "units": "SI",
    "run": {"t_end": 0.002, "dt": 1e-5, "output_dt": 1e-4},
    "masses": [
      {"id": "fwd/block", "mass": 10, "inertia": [1, 1, 1], "position": [0, 0, -1]},
      {"id": "fwd", "mass": 10, "inertia": [1, 1, 1], "position": [1, 0, -1]}
    ]})");
  const Model m = CompileModelJson(doc, "ids.json", doc.dump());
  const fs::path out = Scratch("ids.h5");
  {
    H5RunWriter w(out.string(), RunWriterOptions{});
    RunSimulation(m, &w);
    REQUIRE(w.committed());
  }
  const h5::File f = h5::File::OpenReadOnly(out.string());
  std::vector<std::string> names;
  for (const h5::Entry& e : f.List("/masses")) names.push_back(e.name);
  CHECK(names == std::vector<std::string>{"fwd", "fwd%2Fblock"});
  CHECK(f.ReadAttrString("/masses/fwd%2Fblock", "id") == "fwd/block");
  CHECK(f.ListAttrs("/masses/fwd").empty());  // its own name: no id attribute
  // Same shape in both groups: nothing of one mass landed in the other.
  std::vector<std::string> a, b;
  for (const h5::Entry& e : f.List("/masses/fwd")) a.push_back(e.name);
  for (const h5::Entry& e : f.List("/masses/fwd%2Fblock")) b.push_back(e.name);
  CHECK(a == b);
  CHECK(f.ReadDoubles("/masses/fwd%2Fblock/position")[0] == 0.0);
  CHECK(f.ReadDoubles("/masses/fwd/position")[0] == 1.0);
  fs::remove_all(out.parent_path());
}

TEST_CASE("the same run gives the same file byte for byte on the SSE2, AVX2 "
          "and AVX-512 code paths") {
  // OPENKRASH_CPU caps the paths the engine picks (lanes.h); whatever this
  // CPU lacks simply falls back, so the check is as wide as the CPU allows.
  const std::string bin = OPENKRASH_BINARY;
  const std::string model = std::string(OPENKRASH_SOURCE_DIR) + "/cases/section-drop.json";
  const fs::path dir = Scratch("cpu");
  fs::create_directories(dir);
  auto run = [&](const char* cpu) {
    const fs::path out = dir / (std::string(cpu) + ".h5");
    const std::string cmd = "OPENKRASH_CPU=" + std::string(cpu) + " '" + bin + "' run '" + model +
                            "' -o '" + out.string() + "' -q > /dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(out, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string sse2 = run("sse2"), avx2 = run("avx2"), best = run("native");
  REQUIRE(sse2.size() > 100000);
  CHECK(sse2 == avx2);
  CHECK(sse2 == best);
  fs::remove_all(dir);
}
