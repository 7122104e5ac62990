// Result paths of ids (SPEC §1.14: any id is allowed; SPEC §5: one group
// per mass, beam, spring, occupant, volume).
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "engine/channels.h"
#include "test_models.h"

using namespace openkrash;
using namespace openkrash::test;

TEST_CASE("an id is one result path name: slash and percent encoded, dot "
          "names escaped, other ids unchanged") {
  CHECK(PathName("floor") == "floor");
  CHECK(PathName("FS 120.5 BL-10") == "FS 120.5 BL-10");
  CHECK(PathName("fwd/block") == "fwd%2Fblock");
  CHECK(PathName("/") == "%2F");
  CHECK(PathName("50%") == "50%25");
  CHECK(PathName("%2F") == "%252F");  // not confused with an escaped slash
  CHECK(PathName(".") == "%2E");
  CHECK(PathName("..") == "%2E%2E");
  CHECK(PathName("...") == "...");
  CHECK(PathName("a.b") == "a.b");
}

TEST_CASE("masses whose ids nest or escape to look alike get separate "
          "channel groups") {
  ModelSpec s = Spec(1e-3, 1e-4);
  const std::vector<std::string> ids = {"fwd", "fwd/block", "fwd%2Fblock", ".", "/"};
  for (size_t k = 0; k < ids.size(); ++k) s.masses.push_back(Mass(ids[k], 1.0, {double(k), 0, -1}));
  const Model m = Compile(s);
  std::set<std::string> groups;
  size_t mass_channels = 0;
  for (const ChannelInfo& c : DescribeChannels(m)) {
    if (c.path.rfind("masses/", 0) != 0) continue;
    ++mass_channels;
    // masses/<name>/<quantity>: exactly three levels.
    const size_t a = c.path.find('/'), b = c.path.find('/', a + 1);
    REQUIRE(b != std::string::npos);
    CHECK(c.path.find('/', b + 1) == std::string::npos);
    groups.insert(c.path.substr(a + 1, b - a - 1));
  }
  CHECK(groups == std::set<std::string>{"fwd", "fwd%2Fblock", "fwd%252Fblock", "%2E", "%2F"});
  CHECK(mass_channels == ids.size() * 8);
}
