// The real somaplan-daemon binary as a subprocess: SIGKILL mid-work and restart on the same
// database loses no accepted job; SIGTERM drains and exits 0.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <fstream>
#include <set>
#include <sstream>

#include "support.h"

namespace somaplan::test {
namespace {

json distinct_cube_job(int i) {
  // A different robot makes a different job (no dedup, no cache): each one is planned.
  return {{"figure", "cube"}, {"robot", {{"cubit_mm", 20.0 + 0.5 * i}}}};
}

std::string integrity(const std::string& db_path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
    return "open";
  sqlite3_stmt* st = nullptr;
  std::string out = "no answer";
  if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW)
    out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Daemon, SigkillLosesNoAcceptedJob) {
  TempDir dir;
  const std::string data = dir.file("data");
  std::vector<std::string> accepted;
  {
    Daemon d(data, {"--workers", "1", "--lease", "5"});
    ASSERT_NE(d.port, 0) << read_file(d.log);
    for (int i = 0; i < 10; ++i) {
      auto r = post_json(d.port, "/v1/jobs", distinct_cube_job(i));
      ASSERT_EQ(r.status, 202) << r.body;
      accepted.push_back(r.body_json()["id"]);
    }
    // Kill as soon as one is running (or done): the rest are queued or mid-plan.
    wait_until(
        [&] {
          auto s = http(d.port, "GET", "/v1/stats").body_json();
          return s.is_object() && (s["jobs"]["running"] > 0 || s["jobs"]["succeeded"] > 0);
        },
        10);
    d.kill_hard();
  }
  EXPECT_EQ(integrity(data + "/somaplan.db"), "ok");
  Daemon again(data, {"--workers", "2"});
  ASSERT_NE(again.port, 0) << read_file(again.log);
  std::set<std::string> seen;
  for (const auto& id : accepted) {
    const json j = wait_for_job(again.port, id, 40);
    EXPECT_EQ(j.value("state", ""), "succeeded") << id << " " << j.dump();
    seen.insert(id);
  }
  EXPECT_EQ(seen.size(), accepted.size());
  auto listed = http(again.port, "GET", "/v1/jobs?limit=100").body_json();
  EXPECT_EQ(listed["jobs"].size(), accepted.size());
  EXPECT_EQ(again.terminate_and_wait(20), 0);
  EXPECT_EQ(integrity(data + "/somaplan.db"), "ok");
  EXPECT_NE(read_file(again.log).find("recovered orphaned jobs"), std::string::npos)
      << "the restart should have requeued the job that was running";
}

TEST(Daemon, SigtermDrainsExitsZeroAndRequeuedJobsFinishAfterRestart) {
  TempDir dir;
  const std::string data = dir.file("data");
  std::vector<std::string> accepted;
  int code = -1;
  {
    Daemon d(data, {"--workers", "1", "--grace", "0.5"});
    ASSERT_NE(d.port, 0) << read_file(d.log);
    // A long job first (support.h's slow_job: minutes), then short ones queued behind it.
    auto longjob = post_json(d.port, "/v1/jobs", slow_job());
    ASSERT_EQ(longjob.status, 202) << longjob.body;
    const std::string long_id = longjob.body_json()["id"];
    for (int i = 0; i < 3; ++i) {
      auto r = post_json(d.port, "/v1/jobs", distinct_cube_job(100 + i));
      ASSERT_EQ(r.status, 202);
      accepted.push_back(r.body_json()["id"]);
    }
    ASSERT_TRUE(wait_until(
        [&] {
          return http(d.port, "GET", "/v1/jobs/" + long_id).body_json()["state"] == "running";
        },
        10));
    code = d.terminate_and_wait(15);
    const std::string log = read_file(d.log);
    EXPECT_NE(log.find("draining"), std::string::npos) << log;
    EXPECT_NE(log.find("job=" + long_id + " requeued (drain)"), std::string::npos) << log;
    EXPECT_NE(log.find("stopped cleanly"), std::string::npos);
  }
  EXPECT_EQ(code, 0);
  EXPECT_EQ(integrity(data + "/somaplan.db"), "ok");
  // After the restart the queued short jobs run (the long one is queued again: cancel it).
  Daemon again(data, {"--workers", "2"});
  ASSERT_NE(again.port, 0);
  for (const auto& id : accepted)
    EXPECT_EQ(wait_for_job(again.port, id, 40).value("state", ""), "succeeded");
  auto queued_or_running = http(again.port, "GET", "/v1/jobs?state=running").body_json()["jobs"];
  for (const auto& j : queued_or_running)
    http(again.port, "DELETE", "/v1/jobs/" + j["id"].get<std::string>());
  // The body in a variable: a range-for over a member of a temporary reads freed memory (ASan).
  const auto queued = http(again.port, "GET", "/v1/jobs?state=queued").body_json()["jobs"];
  for (const auto& j : queued) http(again.port, "DELETE", "/v1/jobs/" + j["id"].get<std::string>());
  EXPECT_EQ(again.terminate_and_wait(15), 0);
}

TEST(Daemon, NewJobsDuringTheDrainGet503) {
  TempDir dir;
  const std::string data = dir.file("data");
  Daemon d(data, {"--workers", "1", "--grace", "3"});
  ASSERT_NE(d.port, 0);
  auto longjob = post_json(d.port, "/v1/jobs", slow_job());
  ASSERT_EQ(longjob.status, 202);
  const std::string id = longjob.body_json()["id"];
  ASSERT_TRUE(wait_until(
      [&] { return http(d.port, "GET", "/v1/jobs/" + id).body_json()["state"] == "running"; }, 10));
  d.signal(SIGTERM);
  // The listener keeps answering during the grace period: new work is refused, reads work.
  ASSERT_TRUE(wait_until([&] { return http(d.port, "GET", "/readyz").status == 503; }, 3));
  auto r = post_json(d.port, "/v1/jobs", distinct_cube_job(7));
  EXPECT_EQ(r.status, 503) << r.body;
  EXPECT_EQ(http(d.port, "GET", "/v1/jobs/" + id).status, 200);
  ASSERT_TRUE(wait_until([&] { return !d.running(); }, 15));
  EXPECT_EQ(d.child->exit_status_or(-1), 0);  // exited (not killed by a signal) with 0
}

}  // namespace
}  // namespace somaplan::test
