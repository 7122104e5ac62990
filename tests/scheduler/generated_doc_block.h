#pragma once
// A block of a docs page that the code generates (between a BEGIN and an
// END marker): the test checks that the page holds exactly what the code
// gives, and with OPENKRASH_UPDATE_DOCS=1 rewrites the block instead.
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include <catch2/catch.hpp>

namespace openkrash {

// Returns the block as generated ("\n" + want + "\n").
inline std::string CheckGeneratedDocBlock(const std::string& path, const std::string& begin, const std::string& end,
                                          const std::string& generated) {
  std::ifstream in(path);
  REQUIRE(in);
  std::string doc(std::istreambuf_iterator<char>(in), {});
  const size_t a = doc.find(begin);
  REQUIRE(a != std::string::npos);
  const size_t b = doc.find(end, a);
  REQUIRE(b != std::string::npos);
  const std::string have = doc.substr(a + begin.size(), b - a - begin.size());
  const std::string want = "\n" + generated + "\n";
  if (have != want && std::getenv("OPENKRASH_UPDATE_DOCS")) {
    doc.replace(a + begin.size(), b - a - begin.size(), want);
    std::ofstream(path) << doc;
    return want;
  }
  INFO("run OPENKRASH_UPDATE_DOCS=1 build/tests/scheduler_tests \"docs/results-format.md*\" to regenerate");
  CHECK(have == want);
  return want;
}

}  // namespace openkrash
