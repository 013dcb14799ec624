// The API over a real socket against the engine and a real database: every endpoint, every
// error status, dedup, the cache for moved copies, cancellation, concurrency.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "somaplan/api/sha256.h"
#include "somaplan/check/check.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"
#include "somaplan/plan/plan_json.h"
#include "somaplan/solve/solver.h"
#include "support.h"

namespace somaplan::test {
namespace {

json cube_job(int dx = 0, int dy = 0, json extra = json::object()) {
  json j = {{"shape", {{"cells", cube_cells(dx, dy)}}}};
  for (auto& [k, v] : extra.items()) j[k] = v;
  return j;
}

void expect_error(const HttpResult& r, int status, const std::string& code = "") {
  EXPECT_EQ(r.status, status) << r.body;
  const json b = r.body_json();
  ASSERT_TRUE(b.contains("error")) << r.body;
  EXPECT_TRUE(b["error"].contains("code"));
  EXPECT_TRUE(b["error"].contains("message"));
  EXPECT_TRUE(b["error"].contains("details"));
  if (!code.empty()) {
    EXPECT_EQ(b["error"]["code"], code) << r.body;
  }
}

TEST(Http, RoundTripSubmitPollPlanVal2SolutionsLists) {
  TestServer s;
  auto r = post_json(s.port, "/v1/jobs", {{"figure", "cube"}});
  ASSERT_EQ(r.status, 202) << r.body;
  const json accepted = r.body_json();
  const std::string id = accepted["id"];
  EXPECT_EQ(accepted["state"], "queued");
  EXPECT_EQ(accepted["shape_hash"].get<std::string>().size(), 64u);
  EXPECT_EQ(r.header("location"), "/v1/jobs/" + id);

  const json done = wait_for_job(s.port, id);
  ASSERT_EQ(done["state"], "succeeded") << done.dump();
  ASSERT_FALSE(done["plans"].empty());
  EXPECT_GT(done["progress"]["solutions_examined"].get<uint64_t>(), 0u);
  EXPECT_GE(done["timings"]["planning_s"].get<double>(), 0);
  EXPECT_TRUE(done["timings"]["finished_at"].is_string());

  const std::string plan_id = done["plans"][0];
  auto plan = http(s.port, "GET", "/v1/plans/" + plan_id);
  ASSERT_EQ(plan.status, 200);
  EXPECT_EQ(plan.header("content-type"), "application/json");
  const Plan p = plan_from_json(plan.body_json());
  EXPECT_EQ(p.steps.size(), 7u);
  EXPECT_FALSE(check_plan(p).has_value());

  auto val2 = http(s.port, "GET", "/v1/plans/" + plan_id + "/val2");
  ASSERT_EQ(val2.status, 200) << val2.body;
  EXPECT_NE(val2.body.find(".PROGRAM"), std::string::npos);
  auto module = http(s.port, "GET", "/v1/plans/" + plan_id + "/val2?format=module");
  ASSERT_EQ(module.status, 200) << module.body;
  EXPECT_NE(module.body, val2.body);
  // Each form carries the SHA-256 of exactly its bytes (somaplan-client verifies it).
  EXPECT_EQ(val2.header("x-content-sha256"), api::sha256_hex(val2.body));
  EXPECT_EQ(module.header("x-content-sha256"), api::sha256_hex(module.body));
  EXPECT_NE(val2.header("x-content-sha256"), module.header("x-content-sha256"));
  expect_error(http(s.port, "GET", "/v1/plans/" + plan_id + "/val2?format=pdf"), 400, "bad_query");

  const std::string hash = accepted["shape_hash"];
  auto plans = http(s.port, "GET", "/v1/shapes/" + hash + "/plans");
  ASSERT_EQ(plans.status, 200);
  EXPECT_EQ(plans.body_json()["plans"][0]["id"], plan_id);
  auto sols = http(s.port, "GET", "/v1/shapes/" + hash + "/solutions");
  ASSERT_EQ(sols.status, 200);
  const json sol = sols.body_json()["solutions"];
  ASSERT_EQ(sol.size(), done["plans"].size());
  EXPECT_EQ(sol[0]["parts"].size(), 7u);  // seven parts, each with its cells

  auto list = http(s.port, "GET", "/v1/jobs?state=succeeded");
  ASSERT_EQ(list.status, 200);
  EXPECT_EQ(list.body_json()["jobs"].size(), 1u);
  EXPECT_TRUE(http(s.port, "GET", "/v1/jobs?state=queued").body_json()["jobs"].empty());
}

TEST(Http, IdenticalRequestGetsTheSameJobAndAMovedCopyTheCache) {
  TestServer s;
  auto first = post_json(s.port, "/v1/jobs", cube_job());
  ASSERT_EQ(first.status, 202);
  const std::string id = first.body_json()["id"];
  auto again = post_json(s.port, "/v1/jobs", cube_job());
  ASSERT_EQ(again.status, 200);
  EXPECT_EQ(again.body_json()["id"], id);
  EXPECT_EQ(again.body_json()["disposition"], "existing");
  ASSERT_EQ(wait_for_job(s.port, id)["state"], "succeeded");

  // The cube moved across the table and turned: answered at once from the cache.
  const json moved_cells = turned_cells(cube_cells(), 1, 12, -5);
  auto moved = post_json(s.port, "/v1/jobs", {{"shape", {{"cells", moved_cells}}}});
  ASSERT_EQ(moved.status, 200) << moved.body;
  const json m = moved.body_json();
  EXPECT_EQ(m["disposition"], "cached");
  EXPECT_NE(m["id"], id);
  EXPECT_EQ(m["state"], "succeeded");
  EXPECT_EQ(m["source_job"], id);
  EXPECT_EQ(m["shape_hash"], first.body_json()["shape_hash"]);
  ASSERT_FALSE(m["plans"].empty());
  const Plan p = plan_from_json(
      http(s.port, "GET", "/v1/plans/" + m["plans"][0].get<std::string>()).body_json());
  const auto v = check_plan(p);
  EXPECT_FALSE(v.has_value()) << to_string(*v);
  Cells expected;
  for (const auto& c : moved_cells) expected.push_back({c[0], c[1], c[2]});
  EXPECT_EQ(p.target.cells, sorted(expected));  // in the orientation submitted

  auto stats = http(s.port, "GET", "/v1/stats").body_json();
  EXPECT_EQ(stats["cache"]["hits"], 1);
  EXPECT_EQ(stats["cache"]["dedup_hits"], 1);
  EXPECT_EQ(stats["planner"]["runs"], 1);
  EXPECT_EQ(stats["jobs"]["succeeded"], 2);
  // Both jobs' plans are listed under the one shape hash.
  auto plans =
      http(s.port, "GET", "/v1/shapes/" + m["shape_hash"].get<std::string>() + "/plans?limit=1");
  EXPECT_EQ(plans.body_json()["plans"].size(), 1u);
  const json cursor = plans.body_json()["next_cursor"];
  ASSERT_TRUE(cursor.is_string());
  auto page2 = http(s.port, "GET",
                    "/v1/shapes/" + m["shape_hash"].get<std::string>() +
                        "/plans?limit=1&cursor=" + cursor.get<std::string>());
  ASSERT_EQ(page2.body_json()["plans"].size(), 1u);
  EXPECT_NE(page2.body_json()["plans"][0]["id"], plans.body_json()["plans"][0]["id"]);
}

TEST(Http, AJobWithoutAPlanSaysWhy) {
  // Without the last-part push no cube solution is assemblable (RULES.md 8): the job ends
  // no_plan and its outcome counts every examined solution under the rule that refuted it.
  TestServer s;
  auto r =
      post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"robot", {{"allow_last_push", false}}}});
  ASSERT_EQ(r.status, 202) << r.body;
  const json done = wait_for_job(s.port, r.body_json()["id"]);
  ASSERT_EQ(done["state"], "no_plan") << done.dump();
  const json& outcome = done["outcome"];
  ASSERT_TRUE(outcome.is_object()) << done.dump();
  uint64_t refuted = 0;
  for (const auto& [reason, n] : outcome["failures"].items()) {
    EXPECT_NE(reason, "none");
    refuted += n.get<uint64_t>();
  }
  EXPECT_GT(outcome["solutions_examined"].get<uint64_t>(), 0u);
  EXPECT_EQ(refuted, outcome["solutions_examined"].get<uint64_t>());
  EXPECT_GT(outcome["failures"].value("finger_clearance", 0u), 0u);
  // A job with a plan has an outcome too, and it counts the assemblable solutions as none.
  auto ok = post_json(s.port, "/v1/jobs", {{"figure", "cube"}});
  const json good = wait_for_job(s.port, ok.body_json()["id"]);
  ASSERT_EQ(good["state"], "succeeded");
  EXPECT_GT(good["outcome"]["failures"].value("none", 0u), 0u);
  // The planner's readings stricter than RULES.md (docs/assembly-planner.md) say how many
  // solutions legal by the rules alone each refused: the cube's settled push refuses most.
  const json& stricter = good["outcome"]["stricter_refused"];
  ASSERT_TRUE(stricter.is_object()) << good["outcome"].dump();
  for (const char* reading :
       {"padded_conflict", "unsettled_push", "unstable_closing", "closing_too_many"})
    EXPECT_TRUE(stricter.contains(reading) && stricter[reading].is_number_unsigned())
        << reading << " in " << stricter.dump();
  EXPECT_GT(stricter.value("unsettled_push", 0u) + stricter.value("padded_conflict", 0u), 0u)
      << stricter.dump();
  // With no regrasp allowed, every solution needs an orientation the parts cannot reach.
  auto none =
      post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"robot", {{"max_manipulations", 0}}}});
  const json unreachable = wait_for_job(s.port, none.body_json()["id"]);
  ASSERT_EQ(unreachable["state"], "no_plan") << unreachable.dump();
  EXPECT_GT(unreachable["outcome"]["placements_unreachable"].get<uint64_t>(), 0u);
}

TEST(Http, TurnedCopiesOfAnAsymmetricFigureGetTurnedCheckedPlans) {
  // The chair has no vertical symmetry: a turned copy needs the plan really turned.
  const Figure* chair = find_figure("chair");
  ASSERT_NE(chair, nullptr);
  ASSERT_EQ(vertical_symmetries(chair->shape).size(), 1u);
  TestServer s;
  auto first = post_json(s.port, "/v1/jobs", {{"figure", "chair"}});
  ASSERT_EQ(first.status, 202) << first.body;
  const json done = wait_for_job(s.port, first.body_json()["id"]);
  ASSERT_EQ(done["state"], "succeeded") << done.dump();
  const json original = cells_to_json(chair->shape.cells);
  for (int q = 1; q < 4; ++q) {
    const json cells = turned_cells(original, q, 3 * q, -q);
    auto r = post_json(s.port, "/v1/jobs", {{"shape", {{"cells", cells}}}});
    ASSERT_EQ(r.status, 200) << r.body;
    const json j = r.body_json();
    EXPECT_EQ(j["disposition"], "cached");
    EXPECT_EQ(j["shape_hash"], done["shape_hash"]);
    const Plan p = plan_from_json(
        http(s.port, "GET", "/v1/plans/" + j["plans"][0].get<std::string>()).body_json());
    const auto v = check_plan(p);
    EXPECT_FALSE(v.has_value()) << "turn " << q << ": " << to_string(*v);
    Cells expected;
    for (const auto& c : cells) expected.push_back({c[0], c[1], c[2]});
    EXPECT_EQ(p.target.cells, sorted(expected));
    Cells finals;
    for (const Step& st : p.steps)
      finals.insert(finals.end(), st.final_cells.begin(), st.final_cells.end());
    EXPECT_EQ(sorted(finals), sorted(expected));  // the parts fill the shape as submitted
  }
  // Laid on its back it is another shape (gravity tells): planned, not answered from the cache.
  json side = json::array();
  for (const auto& c : original) side.push_back({c[2], c[1], c[0]});
  auto m = post_json(s.port, "/v1/jobs", {{"shape", {{"cells", side}}}});
  EXPECT_EQ(m.status, 202) << m.body;
  EXPECT_NE(m.body_json()["shape_hash"], done["shape_hash"]);
}

TEST(Http, DeadlineEndsBoredAndAQueuedTwinIsAnsweredByTheWorkerFromTheCache) {
  TestServer::Options o;
  o.workers = 1;
  TestServer s(o);
  // The one worker is busy with a job that its deadline stops...
  auto slow = post_json(s.port, "/v1/jobs",
                        {{"figure", "bedlam"},
                         {"options", {{"boredom", false}, {"best_k", 16}, {"deadline_s", 0.3}}}});
  ASSERT_EQ(slow.status, 202);
  // ...so the cube and its moved twin both wait in the queue.
  auto a = post_json(s.port, "/v1/jobs", cube_job());
  auto b = post_json(s.port, "/v1/jobs", cube_job(20, 20));
  ASSERT_EQ(a.status, 202);
  ASSERT_EQ(b.status, 202) << "the twin must be queued, not answered at submission";
  // Complete search of the Bedlam cube outlasts 0.3 s: the deadline stops it, and it ends bored
  // keeping whatever plans it found (docs/api.md "Job states").
  const json bored = wait_for_job(s.port, slow.body_json()["id"], 20);
  EXPECT_EQ(bored["state"], "bored") << bored.dump();
  EXPECT_LT(bored["timings"]["planning_s"].get<double>(), 0.3 + 2.0) << "deadline not enforced";
  EXPECT_EQ(wait_for_job(s.port, a.body_json()["id"])["state"], "succeeded");
  const json twin = wait_for_job(s.port, b.body_json()["id"]);
  EXPECT_EQ(twin["state"], "succeeded");
  EXPECT_EQ(twin["source_job"], a.body_json()["id"]);
  EXPECT_EQ(http(s.port, "GET", "/v1/stats").body_json()["planner"]["runs"], 2);  // bedlam, cube
}

TEST(Http, IdempotencyKey) {
  TestServer::Options o;
  o.workers = 1;
  TestServer s(o);
  const std::map<std::string, std::string> key = {{"Idempotency-Key", "abc-123"}};
  auto a = post_json(s.port, "/v1/jobs", cube_job(), key);
  ASSERT_EQ(a.status, 202);
  auto b = post_json(s.port, "/v1/jobs", cube_job(), key);
  EXPECT_EQ(b.status, 200);
  EXPECT_EQ(b.body_json()["id"], a.body_json()["id"]);
  EXPECT_EQ(b.body_json()["disposition"], "idempotent_replay");
  expect_error(post_json(s.port, "/v1/jobs", cube_job(3, 3), key), 409, "idempotency_conflict");
}

TEST(Http, QueuedJobsCancelAtOnceAndFinishedOnesAre409) {
  TestServer::Options o;
  o.workers = 0;  // nothing runs: jobs stay queued
  o.max_queued = 2;
  TestServer s(o);
  auto a = post_json(s.port, "/v1/jobs", cube_job());
  auto b = post_json(s.port, "/v1/jobs", cube_job(0, 0, {{"options", {{"best_k", 2}}}}));
  ASSERT_EQ(a.status, 202);
  ASSERT_EQ(b.status, 202);
  auto full = post_json(s.port, "/v1/jobs", cube_job(0, 0, {{"options", {{"best_k", 3}}}}));
  expect_error(full, 429, "queue_full");
  EXPECT_FALSE(full.header("retry-after").empty());
  EXPECT_EQ(http(s.port, "GET", "/readyz").status, 503);  // no worker runs

  const std::string id = a.body_json()["id"];
  auto c = http(s.port, "DELETE", "/v1/jobs/" + id);
  ASSERT_EQ(c.status, 200) << c.body;
  EXPECT_EQ(c.body_json()["state"], "cancelled");
  expect_error(http(s.port, "DELETE", "/v1/jobs/" + id), 409, "job_finished");
  expect_error(http(s.port, "DELETE", "/v1/jobs/j_0123456789abcdef"), 404, "job_not_found");
  // A cancelled request is not a cache entry: the same request makes a new job.
  auto again = post_json(s.port, "/v1/jobs", cube_job());
  EXPECT_EQ(again.status, 202);
  EXPECT_NE(again.body_json()["id"], id);
}

TEST(Http, RunningJobIsCancelledThroughThePlannersControl) {
  TestServer::Options o;
  o.workers = 1;
  TestServer s(o);
  // Minutes of work (support.h's slow_job).
  json body = slow_job();
  auto sub = post_json(s.port, "/v1/jobs", body);
  ASSERT_EQ(sub.status, 202) << sub.body;
  const std::string id = sub.body_json()["id"];
  ASSERT_TRUE(wait_until(
      [&] { return http(s.port, "GET", "/v1/jobs/" + id).body_json()["state"] == "running"; }, 10));
  auto c = http(s.port, "DELETE", "/v1/jobs/" + id);
  ASSERT_EQ(c.status, 202) << c.body;
  EXPECT_TRUE(c.body_json()["cancel_requested"].get<bool>());
  const json done = wait_for_job(s.port, id, 20);
  EXPECT_EQ(done["state"], "cancelled") << done.dump();
}

TEST(Http, ConcurrentSubmissionsFromEightThreads) {
  TestServer s;
  constexpr int kThreads = 8, kJobs = 3;
  std::vector<std::vector<std::string>> ids(kThreads);
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kJobs; ++i) {
        // Distinct robots make distinct jobs; job i is the same request in every thread.
        auto r =
            post_json(s.port, "/v1/jobs", cube_job(0, 0, {{"robot", {{"cubit_mm", 20.0 + i}}}}));
        if (r.status == 202 || r.status == 200) ids[t].push_back(r.body_json()["id"]);
      }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) ASSERT_EQ(ids[t].size(), size_t(kJobs));
  for (int t = 1; t < kThreads; ++t) EXPECT_EQ(ids[t], ids[0]);  // dedup across threads
  std::set<std::string> distinct(ids[0].begin(), ids[0].end());
  EXPECT_EQ(distinct.size(), size_t(kJobs));
  for (const auto& id : distinct) EXPECT_EQ(wait_for_job(s.port, id)["state"], "succeeded");
  auto stats = http(s.port, "GET", "/v1/stats").body_json();
  EXPECT_EQ(stats["planner"]["runs"], kJobs);
  EXPECT_EQ(stats["cache"]["dedup_hits"], kThreads * kJobs - kJobs);
}

TEST(Http, ErrorStatusesHaveTheOneShape) {
  TestServer::Options o;
  o.body_limit = 64 * 1024;
  o.header_limit = 4096;
  TestServer s(o);
  expect_error(http(s.port, "GET", "/v1/jobs/j_0000000000000000"), 404, "job_not_found");
  expect_error(http(s.port, "GET", "/v1/jobs/nonsense"), 404, "job_not_found");
  expect_error(http(s.port, "GET", "/v1/plans/p_0000000000000000"), 404, "plan_not_found");
  expect_error(http(s.port, "GET", "/v1/nothing"), 404, "not_found");
  expect_error(http(s.port, "GET", "/v1/shapes/xyz/plans"), 400, "bad_shape_hash");
  expect_error(http(s.port, "GET", "/v1/jobs?limit=0"), 400, "bad_query");
  expect_error(http(s.port, "GET", "/v1/jobs?cursor=-4"), 400, "bad_query");
  expect_error(http(s.port, "GET", "/v1/jobs?state=done"), 400, "bad_query");
  auto m = http(s.port, "PUT", "/v1/jobs");
  expect_error(m, 405, "method_not_allowed");
  EXPECT_EQ(m.header("allow"), "POST, GET");
  auto d = http(s.port, "DELETE", "/v1/stats");
  expect_error(d, 405);
  EXPECT_EQ(d.header("allow"), "GET");
  expect_error(http(s.port, "POST", "/v1/jobs", "{}", {{"Content-Type", "text/plain"}}), 415);
  expect_error(http(s.port, "POST", "/v1/jobs", "{}", {}), 415);
  auto bad =
      http(s.port, "POST", "/v1/jobs", "{\"figure\": ", {{"Content-Type", "application/json"}});
  expect_error(bad, 400);
  EXPECT_EQ(bad.body_json()["error"]["details"]["where"].get<std::string>().rfind("line 1", 0), 0u);
  auto shape = post_json(s.port, "/v1/jobs", {{"shape", {{"cells", {{0, 0, 0}, {0, 0, 0}}}}}});
  expect_error(shape, 400);
  EXPECT_FALSE(shape.body_json()["error"]["details"]["where"].get<std::string>().empty());
  expect_error(http(s.port, "POST", "/v1/jobs", std::string(100 * 1024, ' '),
                    {{"Content-Type", "application/json"}}),
               413, "body_too_large");
  expect_error(http(s.port, "GET", "/v1/stats", "", {{"X-Big", std::string(8000, 'a')}}), 431,
               "headers_too_large");
  // Still up.
  EXPECT_EQ(http(s.port, "GET", "/healthz").status, 200);
}

TEST(Http, TokenGuardsMutationsAndOptionallyReads) {
  TestServer::Options o;
  o.token = "s3cret";
  TestServer s(o);
  expect_error(post_json(s.port, "/v1/jobs", cube_job()), 401, "unauthorized");
  expect_error(post_json(s.port, "/v1/jobs", cube_job(), {{"Authorization", "Bearer wrong"}}), 401);
  expect_error(post_json(s.port, "/v1/jobs", cube_job(), {{"Authorization", "Bearer s3cre"}}), 401);
  auto ok = post_json(s.port, "/v1/jobs", cube_job(), {{"Authorization", "Bearer s3cret"}});
  EXPECT_EQ(ok.status, 202);
  expect_error(http(s.port, "DELETE", "/v1/jobs/" + ok.body_json()["id"].get<std::string>()), 401);
  EXPECT_EQ(http(s.port, "GET", "/v1/stats").status, 200);  // reads open by default

  TestServer::Options closed = o;
  closed.auth_reads = true;
  TestServer t(closed);
  expect_error(http(t.port, "GET", "/v1/stats"), 401);
  EXPECT_EQ(http(t.port, "GET", "/v1/stats", "", {{"Authorization", "Bearer s3cret"}}).status, 200);
  EXPECT_EQ(http(t.port, "GET", "/healthz").status, 200);  // probes stay open
}

TEST(Http, DrainingRefusesNewJobsAndIsNotReady) {
  TestServer s;
  EXPECT_EQ(http(s.port, "GET", "/readyz").status, 200);
  s.api->set_draining(true);
  auto r = post_json(s.port, "/v1/jobs", cube_job());
  expect_error(r, 503, "shutting_down");
  EXPECT_FALSE(r.header("retry-after").empty());
  expect_error(http(s.port, "GET", "/readyz"), 503, "shutting_down");
  EXPECT_EQ(http(s.port, "GET", "/healthz").status, 200);
}

TEST(Http, CorsStaticFilesMetrics) {
  TempDir www;
  std::filesystem::create_directories(www.file("assets"));
  std::ofstream(www.file("index.html")) << "<!doctype html><title>dash</title>";
  std::ofstream(www.file("assets/app.css")) << "body{}";
  TestServer::Options o;
  o.dashboard_dir = www.path;
  TestServer s(o);
  auto pre = http(s.port, "OPTIONS", "/v1/jobs", "",
                  {{"Origin", "http://localhost:5173"}, {"Access-Control-Request-Method", "POST"}});
  EXPECT_EQ(pre.status, 204);
  EXPECT_NE(pre.header("access-control-allow-methods").find("POST"), std::string::npos);
  EXPECT_NE(pre.header("access-control-allow-headers").find("Idempotency-Key"), std::string::npos);
  // Same-origin by default (issue 12 item 10; origin_test.cc has the rest).
  EXPECT_EQ(http(s.port, "GET", "/v1/stats").header("access-control-allow-origin"), "");

  auto index = http(s.port, "GET", "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.header("content-type"), "text/html; charset=utf-8");
  EXPECT_NE(index.body.find("dash"), std::string::npos);
  EXPECT_EQ(http(s.port, "GET", "/assets/app.css").header("content-type"),
            "text/css; charset=utf-8");
  EXPECT_EQ(http(s.port, "GET", "/../../etc/passwd").status, 404);
  EXPECT_EQ(http(s.port, "GET", "/%2e%2e/%2e%2e/etc/passwd").status, 404);
  EXPECT_EQ(http(s.port, "POST", "/assets/app.css", "x").status, 405);

  TestServer bare;  // no dashboard directory: a notice page
  auto notice = http(bare.port, "GET", "/");
  EXPECT_EQ(notice.status, 200);
  EXPECT_NE(notice.body.find("not installed"), std::string::npos);

  auto metrics = http(s.port, "GET", "/metrics");
  EXPECT_EQ(metrics.status, 200);
  EXPECT_EQ(metrics.header("content-type").rfind("text/plain; version=0.0.4", 0), 0u);
  EXPECT_NE(metrics.body.find("# TYPE somaplan_jobs gauge"), std::string::npos);
  EXPECT_NE(metrics.body.find("somaplan_jobs{state=\"queued\"} 0"), std::string::npos);
  EXPECT_NE(metrics.body.find("somaplan_plan_seconds{quantile=\"0.95\"}"), std::string::npos);
  EXPECT_NE(metrics.body.find("somaplan_http_responses_total{code=\"200\"}"), std::string::npos);
}

}  // namespace
}  // namespace somaplan::test
