// service/store.h and service/reply_cache.h: the id and name rules every
// path of the service is built from, the data directory's symlink check,
// the queue state's round trip, and the reply cache's bound.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "service/reply_cache.h"
#include "service/store.h"

namespace openkrash::service {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/okstore-XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() { fs::remove_all(path); }
};

TEST_CASE("sweep ids are s and six digits, nothing else", "[service]") {
  CHECK(IsValidSweepId("s000001"));
  CHECK(IsValidSweepId("s999999"));
  for (const char* bad : {"", "s", "s00001", "s0000001", "S000001", "x000001", "s00000a", "..", "s000001/",
                          "s000001\n", "s00 001"})
    CHECK_FALSE(IsValidSweepId(bad));
}

TEST_CASE("case ids are letters, digits and ._+- as the sweep makes them, never a leading dot, slash or NUL",
          "[service]") {
  CHECK(IsValidCaseId("cb8bd8b7abe97"));  // a directory made before readable ids
  CHECK(IsValidCaseId("v1_pad.stiffness2.5e5-b8bd8b7abe97dc88"));
  CHECK(IsValidCaseId("v7_p-10_mu+0.3-3fa2c0d19b7e4a11"));
  CHECK_FALSE(IsValidCaseId(""));
  CHECK(IsValidCaseId(std::string(128, 'c')));
  CHECK_FALSE(IsValidCaseId(std::string(129, 'c')));
  for (const char* bad : {"..", ".", ".hidden", "a/b", "a%2fb", "c\\d", "c d", "a:b"}) {
    INFO(bad);
    CHECK_FALSE(IsValidCaseId(bad));
  }
  CHECK_FALSE(IsValidCaseId(std::string("c\0d", 3)));
}

TEST_CASE("model names may hold dots but never .. and never start with one", "[service]") {
  CHECK(IsValidModelName("drop"));
  CHECK(IsValidModelName("drop-linear.v2.json"));
  for (const char* bad : {"", ".hidden", "../x", "a..b", "a/b", "/etc/passwd", "a\\b"}) {
    INFO(bad);
    CHECK_FALSE(IsValidModelName(bad));
  }
}

TEST_CASE("a queue state survives its JSON round trip and a bad one is refused", "[service]") {
  SweepState s;
  s.id = "s000042";
  s.seq = 42;
  s.status = kRunning;
  s.name = "n";
  s.total = 90;
  s.total_is_bound = true;
  s.done = 7;
  s.failed = 1;
  const SweepState t = SweepState::FromJson(s.ToJson());
  CHECK(t.ToJson() == s.ToJson());
  nlohmann::json bad = s.ToJson();
  bad["status"] = "sleeping";
  CHECK_THROWS(SweepState::FromJson(bad));
  bad = s.ToJson();
  bad["id"] = "../s000042";
  CHECK_THROWS(SweepState::FromJson(bad));
}

TEST_CASE("Inside follows symlinks: a link out of the data directory is outside", "[service]") {
  TempDir tmp;
  const std::string data = tmp.path + "/data", outside = tmp.path + "/outside";
  fs::create_directories(outside);
  std::ofstream(outside + "/secret.json") << "{}";
  SweepStore store(data);
  std::ofstream(store.ModelsDir() + "/drop.json") << "{}";
  fs::create_symlink(outside + "/secret.json", store.ModelsDir() + "/evil.json");
  fs::create_symlink(store.ModelsDir() + "/drop.json", store.ModelsDir() + "/alias.json");
  CHECK(store.Inside(store.ModelsDir() + "/drop.json"));
  CHECK(store.Inside(store.ModelsDir() + "/alias.json"));  // a link that stays inside is fine
  CHECK_FALSE(store.Inside(store.ModelsDir() + "/evil.json"));
  CHECK_FALSE(store.Inside(store.ModelsDir() + "/../../outside/secret.json"));
  CHECK_FALSE(store.Inside(store.ModelsDir() + "/absent.json"));
  CHECK(store.ModelPath("drop").has_value());
  CHECK_FALSE(store.ModelPath("evil").has_value());
  CHECK(store.ListModels() == std::vector<std::string>{"alias", "drop"});
}

TEST_CASE("ids are never reused: the next one follows the largest on disk", "[service]") {
  TempDir tmp;
  {
    SweepStore store(tmp.path);
    CHECK(store.NextId() == "s000001");
    fs::create_directories(store.SweepDir("s000007"));  // no state: still holds its id
  }
  SweepStore again(tmp.path);
  CHECK(again.NextId() == "s000008");
}

TEST_CASE("the reply cache keeps at most its byte bound, dropping the least recently used", "[service]") {
  ReplyCache cache(4000);
  const std::string v(900, 'x');
  for (int i = 0; i < 4; ++i) cache.Put("k" + std::to_string(i), v);  // 4 x ~902 bytes
  CHECK(cache.Get("k0"));  // k0 is now the most recent
  cache.Put("k4", v);      // over the bound: k1 goes
  CHECK(cache.Get("k0"));
  CHECK_FALSE(cache.Get("k1"));
  CHECK(cache.Get("k4"));
  cache.Put("big", std::string(1001, 'y'));  // over a quarter of the bound: never kept
  CHECK_FALSE(cache.Get("big"));
  CHECK(*cache.Get("k2") == v);
}

}  // namespace
}  // namespace openkrash::service
