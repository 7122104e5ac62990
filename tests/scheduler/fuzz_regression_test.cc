// Replays every input the fuzzers found a problem with (fuzz/regressions/,
// each fixed) and the bundled cases through the fuzz targets' bodies
// (fuzz/fuzz_targets.h): none may crash, trap or throw anything but an
// input error.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"

namespace openkrash {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const uint8_t* Data(const std::string& s) { return reinterpret_cast<const uint8_t*>(s.data()); }

TEST_CASE("the fuzz targets take every kept finding and every bundled case without a crash", "[fuzz]") {
  const fs::path src = OPENKRASH_SOURCE_DIR;
  size_t n = 0;
  for (const fs::path& dir : {src / "fuzz/regressions/model", src / "cases", src / "cases/aircraft"})
    for (const fs::path& f : FilesIn(dir)) {
      INFO(f.string());
      const std::string b = Bytes(f);
      CHECK_NOTHROW(fuzz::FuzzModel(Data(b), b.size()));
      ++n;
    }
  for (const fs::path& dir : {src / "fuzz/regressions/sweep", src / "cases/sweeps"})
    for (const fs::path& f : FilesIn(dir)) {
      INFO(f.string());
      const std::string b = Bytes(f);
      CHECK_NOTHROW(fuzz::FuzzSweep(Data(b), b.size(), (src / "cases/sweeps").string()));
      ++n;
    }
  for (const fs::path& dir : {src / "fuzz/regressions/curve", src / "fuzz/seeds/curve"})
    for (const fs::path& f : FilesIn(dir)) {
      INFO(f.string());
      const std::string b = Bytes(f);
      CHECK_NOTHROW(fuzz::FuzzCurve(Data(b), b.size()));
      ++n;
    }
  CHECK(n > 10);
}

}  // namespace
}  // namespace openkrash
