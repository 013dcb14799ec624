// Load and abuse (issue 12, items 6, 7, 8, 14), each against the real somaplan-daemon binary on a
// real socket with a real SQLite file: no store or cache work on the HTTP I/O threads, every
// insert counted against the limits, cached answers that refer to stored plans, retention, a
// fair share of the queue per client, twins that wait for their original.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <sstream>
#include <thread>

#include "support.h"

namespace somaplan::test {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A cube job that is planned (a robot no other job has: no dedup, no cache).
json distinct_cube_job(int i) {
  return {{"figure", "cube"}, {"robot", {{"cubit_mm", 20.0 + 0.5 * i}}}};
}

// The cube moved on the table: answered from the cube's cache entry.
json moved_cube_job(int dx, int quarter_turns = 0) {
  return {{"shape", {{"cells", turned_cells(cube_cells(), quarter_turns, dx, -dx)}}}};
}

// Bedlam (4x4x4, 13 parts), complete search stopped after max_solutions: seconds of planning.
json bedlam_cells(int dx) {
  json cells = json::array();
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) cells.push_back({x + dx, y, z});
  return cells;
}
json bedlam_job(int dx, int max_solutions) {
  return {{"shape", {{"cells", bedlam_cells(dx)}}},
          {"parts", "bedlam"},
          {"options", {{"boredom", false}, {"best_k", 4}, {"max_solutions", max_solutions}}}};
}

// POST /v1/jobs from a given local address (127.0.0.0/8 is all loopback): another client.
HttpResult post_from(const std::string& local, uint16_t port, const json& body) {
  HttpResult out;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return out;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  ::inet_pton(AF_INET, local.c_str(), &a.sin_addr);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0) {
    ::close(fd);
    return out;
  }
  const std::string text = body.dump();
  const std::string req =
      "POST /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
      "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(text.size()) +
      "\r\nConnection: close\r\n\r\n" + text;
  ::send(fd, req.data(), req.size(), MSG_NOSIGNAL);
  std::string got;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) got.append(buf, size_t(n));
  ::close(fd);
  out.status = raw_status(got);
  const size_t head = got.find("\r\n\r\n");
  if (head != std::string::npos) out.body = got.substr(head + 4);
  return out;
}

// One number from the database file, read by a connection of the test's own.
int64_t count_rows(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  int64_t n = -1;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return n;
}

// The error code of an error answer, wherever the error shape keeps it.
std::string error_code(const HttpResult& r) {
  const json b = r.body_json();
  if (!b.is_object()) return "";
  if (b.contains("code") && b["code"].is_string()) return b["code"];
  if (b.contains("error") && b["error"].is_object()) return b["error"].value("code", "");
  return "";
}

json stats(uint16_t port) {
  return http(port, "GET", "/v1/stats").body_json();
}

std::string submit_and_wait(uint16_t port, const json& body,
                            const std::string& state = "succeeded") {
  auto r = post_json(port, "/v1/jobs", body);
  EXPECT_TRUE(r.status == 202 || r.status == 200) << r.body;
  std::string id = r.body_json().value("id", "");
  EXPECT_EQ(wait_for_job(port, id, 60)["state"], state) << id;
  return id;
}

void wait_running(uint16_t port, const std::string& id) {
  ASSERT_TRUE(wait_until(
      [&] { return http(port, "GET", "/v1/jobs/" + id).body_json()["state"] == "running"; }, 20))
      << id;
}

// ---- item 6 ---------------------------------------------------------------------------------

TEST(Load, IdenticalRepostsAreAnsweredFromTheStoreWithoutCacheWork) {
  TempDir dir;
  Daemon d(dir.file("data"));
  ASSERT_NE(d.port, 0) << read_file(d.log);
  submit_and_wait(d.port, {{"figure", "cube"}});
  auto moved = post_json(d.port, "/v1/jobs", moved_cube_job(6, 1));
  ASSERT_EQ(moved.status, 200) << moved.body;
  ASSERT_EQ(moved.body_json()["disposition"], "cached");
  const auto moved_before = stats(d.port)["cache"]["moved_plans"];
  ASSERT_TRUE(moved_before.is_number()) << stats(d.port).dump();
  EXPECT_GT(moved_before.get<int64_t>(), 0);
  // The solved cube and its moved copy, posted again and again: every answer is the job the
  // store already holds, found by its exact key before any plan is moved or checked.
  for (int i = 0; i < 10; ++i) {
    for (const json& body : {json{{"figure", "cube"}}, moved_cube_job(6, 1)}) {
      auto r = post_json(d.port, "/v1/jobs", body);
      ASSERT_EQ(r.status, 200) << r.body;
      EXPECT_EQ(r.body_json()["disposition"], "existing");
    }
  }
  const json s = stats(d.port);
  EXPECT_EQ(s["cache"]["moved_plans"], moved_before) << s.dump();
  EXPECT_EQ(s["cache"]["dedup_hits"], 20);
}

// Re-posted bodies are parsed once (server/request_memo.h), but what they are answered with is
// the store's: once the job an identical body named is cancelled, the same bytes make a new
// job, and that one is the answer from then on. Bodies that differ in one byte stay apart.
TEST(Load, IdenticalRepostsFollowTheStoredJobNotAParsedCopy) {
  TestServer::Options o;
  o.workers = 0;  // the jobs stay queued until cancelled
  TestServer s(o);
  const json body = {{"figure", "cube"}, {"options", {{"best_k", 2}}}};
  const auto first = post_json(s.port, "/v1/jobs", body);
  ASSERT_EQ(first.status, 202) << first.body;
  const std::string a = first.body_json()["id"];
  const auto again = post_json(s.port, "/v1/jobs", body);
  ASSERT_EQ(again.status, 200) << again.body;
  EXPECT_EQ(again.body_json()["disposition"], "existing");
  EXPECT_EQ(again.body_json()["id"], a);
  EXPECT_EQ(again.body_json()["state"], "queued");

  const auto other =
      post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"options", {{"best_k", 3}}}});
  ASSERT_EQ(other.status, 202) << other.body;
  EXPECT_NE(other.body_json()["id"], a);

  ASSERT_EQ(http(s.port, "DELETE", "/v1/jobs/" + a).status, 200);
  const auto after = post_json(s.port, "/v1/jobs", body);
  ASSERT_EQ(after.status, 202) << "a cancelled job is not an identical request's answer: "
                               << after.body;
  const std::string b = after.body_json()["id"];
  EXPECT_NE(b, a);
  const auto then = post_json(s.port, "/v1/jobs", body);
  ASSERT_EQ(then.status, 200) << then.body;
  EXPECT_EQ(then.body_json()["id"], b);
  EXPECT_EQ(then.body_json()["state"], "queued");
  EXPECT_EQ(http(s.port, "GET", "/v1/jobs/" + a).body_json()["state"], "cancelled");
}

TEST(Load, HealthzAnswersWhileAPostWaitsForTheDatabase) {
  TempDir dir;
  Daemon d(dir.file("data"), {"--io-threads", "1"});
  ASSERT_NE(d.port, 0) << read_file(d.log);
  submit_and_wait(d.port, {{"figure", "cube"}});
  // Another process holds the database's write lock: the next insert waits for it (busy
  // timeout). That wait must not hold the only I/O thread.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(dir.file("data/somaplan.db").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  std::atomic<bool> post_done{false};
  HttpResult posted;
  std::thread poster([&] {
    posted = post_json(d.port, "/v1/jobs", distinct_cube_job(1));
    post_done = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string health =
      raw_exchange(d.port, "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 3);
  const bool answered_while_waiting = !post_done.load();
  sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  poster.join();
  EXPECT_EQ(raw_status(health), 200) << health;
  EXPECT_TRUE(answered_while_waiting);
  EXPECT_EQ(posted.status, 202) << posted.body;
}

// ---- item 7 ---------------------------------------------------------------------------------

TEST(Load, CachedAnswersCountAgainstTheQueueLimit) {
  TempDir dir;
  Daemon d(dir.file("data"), {"--workers", "1", "--max-queued", "2"});
  ASSERT_NE(d.port, 0) << read_file(d.log);
  submit_and_wait(d.port, {{"figure", "cube"}});
  auto busy = post_json(d.port, "/v1/jobs", slow_job());
  ASSERT_EQ(busy.status, 202) << busy.body;
  const std::string bedlam = busy.body_json()["id"];
  wait_running(d.port, bedlam);
  // Two clients fill the two slots (one each: within the fair share of each).
  ASSERT_EQ(post_from("127.0.0.2", d.port, distinct_cube_job(1)).status, 202);
  ASSERT_EQ(post_from("127.0.0.3", d.port, distinct_cube_job(2)).status, 202);
  // The queue is full: a moved copy of the solved cube is an insert like any other.
  auto cached = post_from("127.0.0.4", d.port, moved_cube_job(7));
  EXPECT_EQ(cached.status, 429) << cached.body;
  EXPECT_EQ(error_code(cached), "queue_full") << cached.body;
  http(d.port, "DELETE", "/v1/jobs/" + bedlam);
}

TEST(Load, CachedCopiesReferToTheStoredPlans) {
  TempDir dir;
  Daemon d(dir.file("data"));
  ASSERT_NE(d.port, 0) << read_file(d.log);
  const std::string db = dir.file("data/somaplan.db");
  submit_and_wait(d.port, {{"figure", "cube"}});
  const char* kPlanBytes = "SELECT COALESCE(SUM(LENGTH(plan_json)), 0) FROM plans";
  const int64_t bytes = count_rows(db, kPlanBytes);
  ASSERT_GT(bytes, 1000);
  // Moved and turned copies: each answer's plans are read like any other, in the copy's frame,
  // but the database holds no second copy of a plan.
  for (int i = 1; i <= 6; ++i) {
    const json body = moved_cube_job(3 * i, i % 4);
    auto r = post_json(d.port, "/v1/jobs", body);
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.body_json()["disposition"], "cached");
    ASSERT_FALSE(r.body_json()["plans"].empty());
    const auto plans = r.body_json()["plans"];  // not a member of a temporary (ASan)
    for (const auto& p : plans) {
      auto plan = http(d.port, "GET", "/v1/plans/" + p.get<std::string>());
      ASSERT_EQ(plan.status, 200) << plan.body;
      json want = body["shape"]["cells"], got = plan.body_json()["target"]["cells"];
      std::sort(want.begin(), want.end());
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, want) << p;
      EXPECT_EQ(http(d.port, "GET", "/v1/plans/" + p.get<std::string>() + "/val2").status, 200);
    }
  }
  EXPECT_EQ(count_rows(db, kPlanBytes), bytes);
}

TEST(Load, FinishedJobsArePrunedByCountNeverAReferencedPlan) {
  TempDir dir;
  Daemon d(dir.file("data"), {"--retain-jobs", "2", "--prune-interval", "0.2"});
  ASSERT_NE(d.port, 0) << read_file(d.log);
  const std::string db = dir.file("data/somaplan.db");
  auto jobs = [&] { return count_rows(db, "SELECT COUNT(*) FROM jobs"); };
  const std::string source = submit_and_wait(d.port, {{"figure", "cube"}});
  const std::string p0 = submit_and_wait(d.port, distinct_cube_job(0));
  auto copy = post_json(d.port, "/v1/jobs", moved_cube_job(4));
  ASSERT_EQ(copy.status, 200) << copy.body;
  const std::string cached = copy.body_json()["id"];
  const std::string p1 = submit_and_wait(d.port, distinct_cube_job(1));
  // The newest two are cached and p1; source is older but cached's plans refer to its plans.
  ASSERT_TRUE(wait_until([&] { return jobs() == 3; }, 10)) << jobs();
  EXPECT_EQ(http(d.port, "GET", "/v1/jobs/" + p0).status, 404);
  for (const std::string& id : {source, cached, p1}) {
    auto j = http(d.port, "GET", "/v1/jobs/" + id);
    ASSERT_EQ(j.status, 200) << id;
    const auto plans = j.body_json()["plans"];  // not a member of a temporary (ASan)
    for (const auto& p : plans)
      EXPECT_EQ(http(d.port, "GET", "/v1/plans/" + p.get<std::string>()).status, 200) << p;
  }
  // One more: cached leaves the newest two, and then nothing refers to source.
  const std::string p2 = submit_and_wait(d.port, distinct_cube_job(2));
  ASSERT_TRUE(wait_until([&] { return jobs() == 2; }, 10)) << jobs();
  EXPECT_EQ(http(d.port, "GET", "/v1/jobs/" + source).status, 404);
  EXPECT_EQ(http(d.port, "GET", "/v1/jobs/" + cached).status, 404);
  EXPECT_EQ(http(d.port, "GET", "/v1/jobs/" + p2).status, 200);
  EXPECT_EQ(count_rows(db, "SELECT COUNT(*) FROM plans WHERE job_id NOT IN (SELECT id FROM jobs)"),
            0);
  EXPECT_EQ(count_rows(db,
                       "SELECT COUNT(*) FROM solutions WHERE job_id NOT IN "
                       "(SELECT id FROM jobs)"),
            0);
  EXPECT_GE(stats(d.port)["retention"]["pruned"].get<int>(), 3);
}

TEST(Load, FinishedJobsArePrunedByAgeNeverALiveOne) {
  TempDir dir;
  Daemon d(dir.file("data"), {"--workers", "1", "--retain-age", "1", "--prune-interval", "0.2"});
  ASSERT_NE(d.port, 0) << read_file(d.log);
  const std::string old = submit_and_wait(d.port, distinct_cube_job(0));
  auto busy = post_json(d.port, "/v1/jobs", slow_job());
  ASSERT_EQ(busy.status, 202) << busy.body;
  const std::string bedlam = busy.body_json()["id"];
  auto queued = post_json(d.port, "/v1/jobs", distinct_cube_job(1));
  ASSERT_EQ(queued.status, 202);
  EXPECT_TRUE(wait_until([&] { return http(d.port, "GET", "/v1/jobs/" + old).status == 404; }, 10));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(http(d.port, "GET", "/v1/jobs/" + bedlam).status, 200);  // running: kept
  EXPECT_EQ(http(d.port, "GET", "/v1/jobs/" + queued.body_json()["id"].get<std::string>()).status,
            200);  // queued: kept
  http(d.port, "DELETE", "/v1/jobs/" + bedlam);
}

// ---- item 8 ---------------------------------------------------------------------------------

TEST(Load, OneClientCannotTakeEveryQueueSlot) {
  TempDir dir;
  // Four slots; each client may hold half of them (the default share).
  Daemon d(dir.file("data"), {"--workers", "1", "--max-queued", "4"});
  ASSERT_NE(d.port, 0) << read_file(d.log);
  auto busy = post_json(d.port, "/v1/jobs", slow_job());
  ASSERT_EQ(busy.status, 202) << busy.body;
  const std::string bedlam = busy.body_json()["id"];
  wait_running(d.port, bedlam);
  int a_accepted = 0;
  HttpResult refused;
  for (int i = 0; i < 4; ++i) {
    auto r = post_from("127.0.0.1", d.port, distinct_cube_job(i));
    if (r.status == 202)
      ++a_accepted;
    else
      refused = r;
  }
  EXPECT_EQ(a_accepted, 2);
  EXPECT_EQ(refused.status, 429) << refused.body;
  EXPECT_EQ(error_code(refused), "client_share_full") << refused.body;
  // Another client still finds its share.
  for (int i = 10; i < 12; ++i) {
    auto r = post_from("127.0.0.2", d.port, distinct_cube_job(i));
    EXPECT_EQ(r.status, 202) << r.body;
  }
  auto full = post_from("127.0.0.3", d.port, distinct_cube_job(20));
  EXPECT_EQ(full.status, 429) << full.body;
  EXPECT_EQ(error_code(full), "queue_full") << full.body;
  http(d.port, "DELETE", "/v1/jobs/" + bedlam);
}

// ---- item 14 --------------------------------------------------------------------------------

TEST(Load, TwinWaitsForItsRunningOriginalAndIsAnsweredFromIt) {
  TempDir dir;
  Daemon d(dir.file("data"), {"--workers", "2"});
  ASSERT_NE(d.port, 0) << read_file(d.log);
  auto first = post_json(d.port, "/v1/jobs", bedlam_job(0, 3000));
  ASSERT_EQ(first.status, 202) << first.body;
  const std::string original = first.body_json()["id"];
  wait_running(d.port, original);
  // The same Bedlam cube moved along the table, same settings, while the original runs; a
  // worker is free, but planning it again would be wasted.
  auto second = post_json(d.port, "/v1/jobs", bedlam_job(9, 3000));
  ASSERT_EQ(second.status, 202) << second.body;
  const std::string twin = second.body_json()["id"];
  EXPECT_EQ(http(d.port, "GET", "/v1/jobs/" + original).body_json()["state"], "running")
      << "the original finished too soon for this test to say anything";
  const json a = wait_for_job(d.port, original, 120);
  const json b = wait_for_job(d.port, twin, 120);
  // 3000 solutions: in the solver's own order (issue 13) the first 400 may hold no plan, and
  // only a succeeded original answers its twins.
  ASSERT_EQ(a["state"], "succeeded") << a.dump();
  EXPECT_EQ(b["state"], "succeeded") << b.dump();
  EXPECT_EQ(b["source_job"], original) << b.dump();
  EXPECT_EQ(b["plans"].size(), a["plans"].size());
  EXPECT_EQ(stats(d.port)["planner"]["runs"], 1);
}

}  // namespace
}  // namespace somaplan::test
