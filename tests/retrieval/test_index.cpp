// The SQLite shape index: round trips, skipping by hash, failures recorded,
// concurrent readers, corrupt/truncated databases, and crash safety under SIGKILL.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "reeb/mesh/errors.h"
#include "reeb/retrieval/index.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace reeb;
using namespace reeb::retrieval;

namespace {

// A fake signature: the file bytes reversed; files containing "BAD" fail.
std::vector<std::uint8_t> fake_signature(const std::string& path) {
  std::string s = reeb::test::read_text(path);
  if (s.find("BAD") != std::string::npos) throw InvalidInputError(path + ": bad mesh");
  return std::vector<std::uint8_t>(s.rbegin(), s.rend());
}

std::vector<std::string> make_files(const std::string& dir, int n, int bad_every = 0) {
  std::vector<std::string> files;
  for (int i = 0; i < n; ++i) {
    std::string p = dir + "/shape_" + std::to_string(1000 + i) + ".off";
    std::string body = "payload " + std::to_string(i) + std::string(static_cast<std::size_t>(200 + i * 7), 'x');
    if (bad_every && i % bad_every == 0) body += " BAD";
    test::write_text(p, body);
    files.push_back(fs::canonical(p).string());
  }
  return files;
}

// Every row must be internally consistent: hash matches the file, signature is the expected one.
void check_rows(const ShapeIndex& index) {
  for (auto& e : index.entries()) {
    CHECK(e.hash == content_hash(e.path));
    if (e.status == EntryStatus::ok) {
      CHECK(e.signature == fake_signature(e.path));
    } else {
      CHECK(e.error.find("bad mesh") != std::string::npos);
      CHECK(e.signature.empty());
    }
  }
}

}  // namespace

TEST_CASE("content hash is FNV-1a 64 of the bytes", "[retrieval][index]") {
  std::string dir = test::scratch_dir("ret_hash");
  test::write_text(dir + "/a", "");
  test::write_text(dir + "/b", "a");
  // Published FNV-1a 64 test vectors.
  CHECK(content_hash(dir + "/a") == "cbf29ce484222325");
  CHECK(content_hash(dir + "/b") == "af63dc4c8601ec8c");
  CHECK_THROWS_AS(content_hash(dir + "/missing"), InvalidInputError);
}

TEST_CASE("index rows round trip", "[retrieval][index]") {
  std::string dir = test::scratch_dir("ret_roundtrip");
  std::string db = dir + "/index.sqlite";
  {
    ShapeIndex index(db);
    CHECK(index.size() == 0);
    IndexEntry e;
    e.path = "/x/a.off";
    e.hash = "0123456789abcdef";
    e.file_size = 42;
    e.format_version = 3;
    e.signature = {1, 2, 3, 0, 255};
    index.put(e);
    e.path = "/x/b.off";
    e.status = EntryStatus::failed;
    e.error = "boom";
    e.signature.clear();
    index.put(e);
    CHECK(index.size() == 2);
  }
  ShapeIndex index(db, ShapeIndex::Mode::read_only);
  auto a = index.find("/x/a.off");
  REQUIRE(a);
  CHECK(a->hash == "0123456789abcdef");
  CHECK(a->file_size == 42);
  CHECK(a->format_version == 3);
  CHECK(a->signature == std::vector<std::uint8_t>{1, 2, 3, 0, 255});
  CHECK(a->status == EntryStatus::ok);
  auto b = index.find("/x/b.off");
  REQUIRE(b);
  CHECK(b->status == EntryStatus::failed);
  CHECK(b->error == "boom");
  CHECK_FALSE(index.find("/x/c.off"));
  CHECK(index.integrity_check() == "ok");
}

TEST_CASE("indexing records failures, skips unchanged files, recomputes changed ones", "[retrieval][index]") {
  std::string dir = test::scratch_dir("ret_indexing");
  auto files = make_files(dir, 20, 7);  // 0, 7, 14 are bad
  ShapeIndex index(dir + "/index.sqlite");
  IndexParams params;
  params.signature = fake_signature;
  std::vector<double> fractions;
  params.progress = [&](std::string_view, double f) { fractions.push_back(f); };

  auto r = index_files(index, collect_mesh_files({dir}), params);
  CHECK(r.files == 20);
  CHECK(r.indexed == 17);
  CHECK(r.failed == 3);
  CHECK(r.skipped == 0);
  CHECK(index.size() == 20);
  check_rows(index);
  REQUIRE(!fractions.empty());
  CHECK(fractions.back() == Approx(1.0));
  CHECK(std::is_sorted(fractions.begin(), fractions.end()));

  // Unchanged: everything skipped (failures too).
  r = index_files(index, files, params);
  CHECK(r.skipped == 20);
  CHECK(r.indexed == 0);

  // One file changed: only it is recomputed.
  test::write_text(files[3], "changed content");
  r = index_files(index, files, params);
  CHECK(r.indexed == 1);
  CHECK(r.skipped == 19);
  check_rows(index);

  // Retry failed after fixing one bad file.
  test::write_text(files[7], "fixed");
  params.retry_failed = true;
  r = index_files(index, files, params);
  CHECK(r.indexed == 1);  // files[7] changed hash; 0 and 14 still fail
  CHECK(r.failed == 2);
  // A new signature format recomputes everything.
  params.format_version = 2;
  r = index_files(index, files, params);
  CHECK(r.indexed + r.failed == 20);
  for (auto& e : index.entries(false)) CHECK(e.format_version == 2);
}

TEST_CASE("jobs and missing paths are validated", "[retrieval][index]") {
  std::string dir = test::scratch_dir("ret_validate");
  ShapeIndex index(dir + "/index.sqlite");
  IndexParams params;
  CHECK_THROWS_AS(index_files(index, {}, params), InvalidInputError);  // no signature function
  params.signature = fake_signature;
  params.jobs = 0;
  CHECK_THROWS_AS(index_files(index, {}, params), InvalidInputError);
  CHECK_THROWS_AS(collect_mesh_files({dir + "/nope"}), InvalidInputError);
  CHECK_THROWS_AS(ShapeIndex(dir + "/absent.sqlite", ShapeIndex::Mode::read_only), InvalidInputError);
}

TEST_CASE("queries run while the indexer writes", "[retrieval][index]") {
  std::string dir = test::scratch_dir("ret_concurrent");
  auto files = make_files(dir, 40);
  std::string db = dir + "/index.sqlite";
  ShapeIndex writer(db);
  std::atomic<bool> done{false};
  std::atomic<int> reads{0};
  std::string reader_error;
  std::thread reader([&] {
    try {
      ShapeIndex r(db, ShapeIndex::Mode::read_only);
      std::size_t last = 0;
      while (!done) {
        auto n = r.entries().size();
        if (n < last) reader_error = "row count went down";
        last = n;
        ++reads;
      }
    } catch (const std::exception& e) {
      reader_error = e.what();
    }
  });
  IndexParams params;
  params.signature = [](const std::string& p) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return fake_signature(p);
  };
  auto rep = index_files(writer, files, params);
  done = true;
  reader.join();
  CHECK(reader_error.empty());
  CHECK(reads > 0);
  CHECK(rep.indexed == 40);
}

TEST_CASE("corrupt, truncated and foreign databases give a clear error", "[retrieval][index]") {
  std::string dir = test::scratch_dir("ret_corrupt");
  SECTION("garbage bytes") {
    test::write_text(dir + "/g.sqlite", std::string(4096, 'G'));
    try {
      ShapeIndex index(dir + "/g.sqlite");
      FAIL("opened a garbage file");
    } catch (const InvalidInputError& e) {
      std::string m = e.what();
      CHECK(m.find("g.sqlite") != std::string::npos);
      CHECK(m.find("not a valid index") != std::string::npos);
    }
  }
  SECTION("truncated") {
    auto files = make_files(dir, 200);
    std::string db = dir + "/t.sqlite";
    {
      ShapeIndex index(db);
      IndexParams params;
      params.signature = [](const std::string& p) {
        auto s = fake_signature(p);
        s.resize(3000, 7);  // spread rows over many pages
        return s;
      };
      index_files(index, files, params);
    }  // closing the last connection checkpoints the WAL into the main file
    REQUIRE_FALSE(fs::exists(db + "-wal"));
    auto size = fs::file_size(db);
    REQUIRE(size > 100000);
    fs::resize_file(db, size / 2);
    try {
      ShapeIndex index(db, ShapeIndex::Mode::read_only);
      FAIL("opened a truncated index");
    } catch (const InvalidInputError& e) {
      std::string m = e.what();
      CHECK(m.find("t.sqlite") != std::string::npos);
      CHECK((m.find("corrupt") != std::string::npos || m.find("not a valid index") != std::string::npos));
    }
  }
  SECTION("foreign SQLite database") {
    {
      ShapeIndex index(dir + "/f.sqlite");
    }
    // Same file with another application id is refused.
    std::string other = dir + "/other.sqlite";
    fs::copy_file(dir + "/f.sqlite", other);
    // Patch the application id in the header (offset 68, big-endian).
    std::fstream f(other, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(68);
    const char id[4] = {0, 0, 0, 1};
    f.write(id, 4);
    f.close();
    CHECK_THROWS_WITH(ShapeIndex(other), Catch::Contains("not a reebtool index"));
  }
  SECTION("empty file in read-only mode") {
    test::write_text(dir + "/e.sqlite", "");
    CHECK_THROWS_WITH(ShapeIndex(dir + "/e.sqlite", ShapeIndex::Mode::read_only), Catch::Contains("empty database"));
  }
}

TEST_CASE("SIGKILL during indexing leaves a valid index that a rerun completes", "[retrieval][index]") {
  std::string dir = test::scratch_dir("ret_sigkill");
  fs::create_directories(dir + "/meshes");
  auto files = make_files(dir + "/meshes", 80, 9);
  std::string db = dir + "/index.sqlite";
  // One worker and 20 ms per file: a full run takes at least 1.6 s, far longer than
  // the five kill delays together (175 ms), so the kills interrupt the run however
  // fast the machine is (3 ms with two workers finished in time on a fast CI host).
  auto slow_signature = [](const std::string& p) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return fake_signature(p);
  };
  { ShapeIndex create(db); }  // the CLI creates it the same way before any work starts
  std::size_t previous = 0;
  const int delays_ms[] = {15, 40, 25, 60, 35};
  int killed_mid_run = 0;
  for (int delay : delays_ms) {
    pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      try {
        ShapeIndex index(db);
        IndexParams params;
        params.signature = slow_signature;
        params.jobs = 1;
        index_files(index, files, params);
      } catch (...) {
        _exit(3);
      }
      _exit(0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) ++killed_mid_run;
    // The index opens (integrity check included), every row is consistent, and progress is kept.
    ShapeIndex index(db, ShapeIndex::Mode::read_only);
    CHECK(index.integrity_check() == "ok");
    check_rows(index);
    CHECK(index.size() >= previous);
    previous = index.size();
  }
  CHECK(killed_mid_run >= 3);
  CHECK(previous < files.size());  // the kills did interrupt the run
  ShapeIndex index(db);
  IndexParams params;
  params.signature = slow_signature;
  auto r = index_files(index, files, params);
  CHECK(r.skipped == previous);
  CHECK(index.size() == files.size());
  check_rows(index);
  std::set<std::string> indexed;
  for (auto& e : index.entries(false)) indexed.insert(e.path);
  CHECK(indexed == std::set<std::string>(files.begin(), files.end()));
}
