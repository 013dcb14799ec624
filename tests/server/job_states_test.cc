// Issue 12 item 12: the job states, decided once (docs/api.md "Job states"), and every transition
// over the real socket and database: queued -> cancelled; running -> succeeded, no_plan, bored
// (deadline, plans found kept), cancelled (plans found kept), failed. (running -> queued, the
// drain, is Daemon.SigtermDrainsExitsZeroAndRequeuedJobsFinishAfterRestart.)
#include <gtest/gtest.h>

#include "support.h"

namespace somaplan::test {
namespace {

json get_job(uint16_t port, const std::string& id) {
  return http(port, "GET", "/v1/jobs/" + id).body_json();
}

// The cube, every plan ranked (best_k 16 over a complete search): seconds of work that finds
// plans early, so a deadline or a cancel stops it with plans in hand.
const json kLongCube = {{"figure", "cube"}, {"options", {{"boredom", false}, {"best_k", 16}}}};

TEST(JobStates, QueuedToCancelledAndRunningToSucceededOrNoPlan) {
  {
    TestServer::Options o;
    o.workers = 0;
    TestServer s(o);
    const auto q = post_json(s.port, "/v1/jobs", {{"figure", "cube"}});
    ASSERT_EQ(q.status, 202);
    EXPECT_EQ(q.body_json()["state"], "queued");
    const auto c = http(s.port, "DELETE", "/v1/jobs/" + q.body_json()["id"].get<std::string>());
    EXPECT_EQ(c.status, 200);
    EXPECT_EQ(c.body_json()["state"], "cancelled");
  }
  TestServer s;
  const auto ok = post_json(s.port, "/v1/jobs", {{"figure", "cube"}});
  const auto none =
      post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"robot", {{"allow_last_push", false}}}});
  const json a = wait_for_job(s.port, ok.body_json()["id"]);
  EXPECT_EQ(a["state"], "succeeded");
  EXPECT_EQ(a["plans"].size(), 1u);
  const json b = wait_for_job(s.port, none.body_json()["id"]);
  EXPECT_EQ(b["state"], "no_plan");
  EXPECT_TRUE(b["plans"].empty());
}

// The cube's 16 best plans take a few tenths of a second, so a deadline of a tenth or so stops
// the run part-way (the search goes on after 16 plans to rank them). Whatever the machine's
// speed, a run stopped by its deadline ends bored with the plans it found, never succeeded
// (before issue 12 one with plans ended succeeded).
TEST(JobStates, ADeadlineEndsBoredKeepingThePlansFound) {
  TestServer s;
  int stopped_with_plans = 0;
  for (double deadline : {0.1, 0.06, 0.15, 0.2, 0.04, 0.25}) {
    json body = kLongCube;
    body["options"]["deadline_s"] = deadline * somaplan::testing::time_scale();
    const auto r = post_json(s.port, "/v1/jobs", body);
    ASSERT_EQ(r.status, 202) << r.body;
    const json done = wait_for_job(s.port, r.body_json()["id"], 30);
    const size_t n = done["plans"].size();
    EXPECT_EQ(done["progress"]["plans_found"], n);
    if (done["state"] == "succeeded") {  // the search ended before the deadline
      EXPECT_EQ(n, 16u);
      continue;
    }
    EXPECT_EQ(done["state"], "bored") << done.dump().substr(0, 400);
    if (n == 0) continue;
    ++stopped_with_plans;
    // The plans found are served like any other.
    EXPECT_EQ(http(s.port, "GET", "/v1/plans/" + done["plans"][0].get<std::string>()).status, 200);
  }
  EXPECT_GT(stopped_with_plans, 0) << "no deadline stopped the run part-way";
}

TEST(JobStates, ARunningJobCancelledAfterItFoundPlansEndsCancelledKeepingThem) {
  TestServer s;
  bool cancelled = false;
  for (int attempt = 0; attempt < 6 && !cancelled; ++attempt) {
    json body = kLongCube;
    body["options"]["deadline_s"] = 600 - attempt;  // a new request each time, not the same job
    const auto r = post_json(s.port, "/v1/jobs", body);
    ASSERT_EQ(r.status, 202) << r.body;
    const std::string id = r.body_json()["id"];
    wait_until(
        [&] {
          const json j = get_job(s.port, id);
          return j["state"] != "queued" &&
                 (j["state"] != "running" || j["progress"]["plans_found"].get<uint64_t>() > 0);
        },
        30);
    const auto c = http(s.port, "DELETE", "/v1/jobs/" + id);
    if (c.status != 202) continue;  // it finished first: try again
    const json done = wait_for_job(s.port, id, 30);
    EXPECT_EQ(done["state"], "cancelled") << done.dump().substr(0, 400);
    EXPECT_FALSE(done["plans"].empty()) << "the plans found before the cancel are kept";
    cancelled = true;
  }
  EXPECT_TRUE(cancelled) << "every run finished before its cancel arrived";
}

TEST(JobStates, ARequestTheWorkerCannotReadEndsFailedWithTheReason) {
  TestServer s;
  storage::JobRecord job;
  job.id = "j_00000000000000f1";
  job.request_json = "{\"shape\": 7}";
  job.input_key = job.exact_key = job.shape_hash = std::string(64, 'a');
  job.created_at = 1;
  ASSERT_EQ(s.store->submit(job, 0).kind, storage::SubmitKind::created);
  // The workers look at the queue at least twice a second.
  const json done = wait_for_job(s.port, job.id, 10);
  EXPECT_EQ(done["state"], "failed");
  EXPECT_EQ(done["error"]["code"], "bad_stored_request") << done.dump();
}

}  // namespace
}  // namespace somaplan::test
