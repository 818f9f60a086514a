// reebtool index / query / evalret end to end: reports, JSON keys, errors,
// and the CLI killed with SIGKILL in the middle of indexing.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/retrieval/index.h"
#include "reeb_available.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace reeb;
using json = nlohmann::json;

namespace {

// A few small closed meshes of distinct shapes.
std::vector<std::string> write_collection(const std::string& dir) {
  std::vector<std::string> out;
  auto put = [&](const Mesh& m, const std::string& name) {
    std::string p = dir + "/" + name;
    save_mesh(m, p);
    out.push_back(fs::canonical(p).string());
  };
  put(test::icosphere(3), "sphere_a.off");
  put(test::icosphere(3, 2.0, Vec3(1, 0, 0)), "sphere_b.off");
  put(test::torus(2, 0.6, 40, 20), "torus_a.off");
  put(test::torus(3, 0.9, 44, 22), "torus_b.off");
  return out;
}

}  // namespace

TEST_CASE("reebtool index, query and evalret on a small collection", "[retrieval][cli]") {
  REEB_REQUIRE_REEBGRAPH();
  std::string dir = test::scratch_dir("ret_cli");
  fs::create_directories(dir + "/meshes");
  auto files = write_collection(dir + "/meshes");
  test::write_text(dir + "/meshes/broken.off", "OFF\n3 1 0\n0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n");
  std::string db = dir + "/index.sqlite";

  auto r = test::run_reebtool("index '" + dir + "/meshes' --db '" + db + "' --jobs 2 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  auto j = json::parse(r.out);
  CHECK(j["files"] == 5);
  CHECK(j["failed"] == 1);
  CHECK(j["indexed"] == 4);
  REQUIRE(j["failures"].size() == 1);
  CHECK(j["failures"][0]["path"].get<std::string>().find("broken.off") != std::string::npos);

  // Rerun: everything unchanged.
  r = test::run_reebtool("index '" + dir + "/meshes' --db '" + db + "' --json");
  REQUIRE(r.exit_code == 0);
  j = json::parse(r.out);
  CHECK(j["skipped"] == 5);
  CHECK(j["indexed"] == 0);

  r = test::run_reebtool("query '" + files[2] + "' --db '" + db + "' --top 3 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  j = json::parse(r.out);
  REQUIRE(j["results"].size() == 3);
  CHECK(j["results"][0]["path"] == files[2]);  // the shape itself first
  CHECK(j["results"][0]["score"].get<double>() == Approx(1.0));
  CHECK(j["results"][0]["matches"].size() == j["query"]["charts"].get<std::size_t>());
  for (auto& res : j["results"]) {
    CHECK(res.contains("path"));
    CHECK(res["score"].get<double>() >= 0);
    CHECK(res["score"].get<double>() <= 1);
    for (auto& m : res["matches"]) CHECK(m.size() == 2);
  }
  CHECK(j["query"]["loops"] == 1);
  CHECK(j["query"].contains("patterns"));

  std::string classes = dir + "/classes.txt";
  test::write_text(classes, "# path class\nmeshes/sphere_a.off sphere\nmeshes/sphere_b.off sphere\n" +
                                files[2] + " torus\n" + files[3] + " torus\n");
  for (std::string method : {"reeb", "d2"}) {
    r = test::run_reebtool("evalret --db '" + db + "' --classes '" + classes + "' --json --method " + method);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    j = json::parse(r.out);
    CHECK(j["models"] == 4);
    for (const char* key : {"nearest_neighbor", "first_tier", "second_tier", "dcg"}) {
      CHECK(j[key].get<double>() >= 0);
      CHECK(j[key].get<double>() <= 1);
    }
  }
  // D2 separates spheres from tori perfectly.
  CHECK(j["nearest_neighbor"].get<double>() == Approx(1.0));
}

TEST_CASE("reebtool retrieval commands report bad input clearly", "[retrieval][cli]") {
  std::string dir = test::scratch_dir("ret_cli_errors");
  test::write_text(dir + "/garbage.sqlite", std::string(3000, 'z'));
  save_mesh(test::icosphere(1), dir + "/s.off");
  auto r = test::run_reebtool("query '" + dir + "/s.off' --db '" + dir + "/garbage.sqlite'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("garbage.sqlite") != std::string::npos);
  CHECK(r.err.find("not a valid index") != std::string::npos);
  r = test::run_reebtool("query '" + dir + "/s.off' --db '" + dir + "/absent.sqlite'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("no such index") != std::string::npos);
  r = test::run_reebtool("index '" + dir + "/nothing_here' --db '" + dir + "/i.sqlite'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("nothing_here") != std::string::npos);
  r = test::run_reebtool("index '" + dir + "'");
  CHECK(r.exit_code == 2);  // --db is required
  r = test::run_reebtool("evalret --db '" + dir + "/garbage.sqlite' --classes '" + dir + "/none.txt'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("none.txt") != std::string::npos);
  r = test::run_reebtool("query '" + dir + "/s.off' --db '" + dir + "/garbage.sqlite' --method nope");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("nope") != std::string::npos);
}

#ifdef REEBTOOL_PATH
TEST_CASE("reebtool index killed with SIGKILL resumes to a complete index", "[retrieval][cli][slow]") {
  REEB_REQUIRE_SHARED_DATA(data);
  REEB_REQUIRE_REEBGRAPH();
  std::string dir = test::scratch_dir("ret_cli_kill");
  std::string db = dir + "/index.sqlite";
  std::string psb = data + "/psb/off";
  std::size_t total = reeb::retrieval::collect_mesh_files({psb}).size();
  std::size_t previous = 0;
  int interrupted = 0;
  // Each round kills the indexer as soon as the index holds a row more than
  // before (polled every 2 ms), not after a fixed delay: fixed delays let a
  // fast machine finish the 38 meshes before the kills, and a slow one be
  // killed before its first row. A round that sees no new row within 120 s
  // kills anyway (and counts as an interruption only if the process was
  // still running).
  for (int round = 0; round < 4; ++round) {
    pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      if (!freopen("/dev/null", "w", stdout)) _exit(126);
      execl(REEBTOOL_PATH, REEBTOOL_PATH, "-q", "index", psb.c_str(), "--db", db.c_str(), "--jobs", "2",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    bool exited = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      try {
        reeb::retrieval::ShapeIndex probe(db, reeb::retrieval::ShapeIndex::Mode::read_only);
        if (probe.size() > previous) break;
      } catch (const reeb::Error&) {
        // not created yet (or mid-creation): keep polling
      }
    }
    if (!exited) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
    }
    if (WIFSIGNALED(status)) ++interrupted;
    reeb::retrieval::ShapeIndex index(db, reeb::retrieval::ShapeIndex::Mode::read_only);
    CHECK(index.integrity_check() == "ok");
    CHECK(index.size() >= previous);
    previous = index.size();
  }
  CHECK(interrupted >= 2);
  auto r = test::run_reebtool("-q index '" + psb + "' --db '" + db + "' --json");
  REQUIRE(r.exit_code == 0);
  auto j = json::parse(r.out);
  CHECK(j["skipped"].get<std::size_t>() == previous);
  CHECK(j["total_rows"].get<std::size_t>() == total);
}
#endif
