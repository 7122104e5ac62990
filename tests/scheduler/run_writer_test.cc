#include "scheduler/run_writer.h"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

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
