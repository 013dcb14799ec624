// Issue 15 item 6, queue operations, over the real socket and a real SQLite file: what each
// worker runs (GET /v1/workers), throughput and latency over a window from the store's job
// timestamps (GET /v1/stats?window=S, the same after a restart), the bulk cancel
// (POST /v1/jobs:cancel), and a job's request as a body POST /v1/jobs takes again
// (GET /v1/jobs/{id}/request).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "somaplan/api/queue_views.h"
#include "support.h"

namespace somaplan::test {
namespace {

// Bedlam over a complete search: a minute or more of planning, so it is still running while a
// test looks; each test cancels it at the end.
const json kSlow = {{"figure", "bedlam"}, {"options", {{"boredom", false}}}};

json get(uint16_t port, const std::string& target) {
  return http(port, "GET", target).body_json();
}

std::string id_of(const HttpResult& r) {
  return r.body_json()["id"].get<std::string>();
}

void wait_running(uint16_t port, const std::string& id) {
  ASSERT_TRUE(wait_until([&] { return get(port, "/v1/jobs/" + id)["state"] == "running"; }, 30))
      << get(port, "/v1/jobs/" + id).dump();
}

TEST(Workers, EachSlotSaysWhatItRunsOrThatItIsIdle) {
  TestServer s;  // two workers
  const auto slow = post_json(s.port, "/v1/jobs", kSlow);
  ASSERT_EQ(slow.status, 202) << slow.body;
  const std::string id = id_of(slow);
  wait_running(s.port, id);

  const auto r = http(s.port, "GET", "/v1/workers");
  ASSERT_EQ(r.status, 200) << r.body;
  const json w = r.body_json();
  EXPECT_EQ(w["count"], 2);
  EXPECT_EQ(w["busy"], 1);
  EXPECT_EQ(w["idle"], 1);
  ASSERT_EQ(w["workers"].size(), 2u);
  int seen = 0;
  const json job = get(s.port, "/v1/jobs/" + id);
  for (int i = 0; i < 2; ++i) {
    const json& slot = w["workers"][i];
    EXPECT_EQ(slot["index"], i);
    EXPECT_EQ(slot["owner"], s.engine->worker_owner(i));
    if (slot["state"] == "busy") {
      ++seen;
      EXPECT_EQ(slot["job"]["id"], id);
      EXPECT_EQ(slot["job"]["name"], "bedlam");
      EXPECT_EQ(slot["job"]["started_at"], job["timings"]["started_at"]);
      EXPECT_GE(slot["job"]["running_s"].get<double>(), 0.0);
      // A job just leased reads stage "" until its first stage starts (docs/api.md, "Stage").
      EXPECT_TRUE(slot["job"]["stage"].is_string()) << slot.dump();
    } else {
      EXPECT_EQ(slot["state"], "idle");
      EXPECT_TRUE(slot["job"].is_null());
    }
  }
  EXPECT_EQ(seen, 1);
  EXPECT_TRUE(w["elsewhere"].empty());

  ASSERT_EQ(http(s.port, "DELETE", "/v1/jobs/" + id).status, 202);
  wait_for_job(s.port, id, 60);
  const json after = get(s.port, "/v1/workers");
  EXPECT_EQ(after["busy"], 0) << after.dump();
  EXPECT_TRUE(after["workers"][0]["job"].is_null());
}

TEST(Workers, ARunningJobLeasedByNoSlotOfThisDaemonIsElsewhere) {
  storage::JobRecord mine, theirs;
  mine.id = "j_0000000000000001";
  mine.lease_owner = "host:1/0";
  mine.request_json = R"({"shape": {"name": "cube", "cells": []}})";
  mine.started_at = 100;
  theirs.id = "j_0000000000000002";
  theirs.lease_owner = "other:7/3";
  theirs.request_json = "not json";
  const json w = api::workers_view({"host:1/0", "host:1/1"}, {mine, theirs}, 130);
  EXPECT_EQ(w["workers"][0]["job"]["id"], mine.id);
  EXPECT_EQ(w["workers"][0]["job"]["name"], "cube");
  EXPECT_DOUBLE_EQ(w["workers"][0]["job"]["running_s"].get<double>(), 30.0);
  EXPECT_TRUE(w["workers"][1]["job"].is_null());
  ASSERT_EQ(w["elsewhere"].size(), 1u);
  EXPECT_EQ(w["elsewhere"][0]["id"], theirs.id);
  EXPECT_EQ(w["elsewhere"][0]["owner"], "other:7/3");
  EXPECT_TRUE(w["elsewhere"][0]["name"].is_null());  // an unreadable request names nothing
}

// Jobs finished at chosen times in a real store: the window holds those inside it, each in its
// minute, and nothing outside.
TEST(StatsWindow, CountsTheJobsFinishedInsideTheWindowByMinute) {
  TempDir dir;
  auto store = storage::Store::open(dir.file("jobs.db"));
  const double t = 1'800'000'000;  // "now"
  struct Job {
    double created, started, finished;
    const char* state;
  };
  const Job jobs[] = {{t - 4100, t - 4050, t - 4000, storage::kSucceeded},  // before the window
                      {t - 1900, t - 1850, t - 1800, storage::kSucceeded},
                      {t - 100, t - 90, t - 30, storage::kNoPlan},
                      {t - 10, t - 5, t + 5, storage::kSucceeded}};  // after it
  for (int i = 0; i < 4; ++i) {
    storage::JobRecord j;
    j.id = "j_00000000000000a" + std::to_string(i);
    j.request_json = "{}";
    j.input_key = j.exact_key = j.shape_hash = "k" + std::to_string(i);
    j.created_at = jobs[i].created;
    ASSERT_EQ(store->submit(j, 0).kind, storage::SubmitKind::created);
    ASSERT_TRUE(store->lease_next("w/0", jobs[i].started, jobs[i].started + 30));
    ASSERT_TRUE(store->finish(j.id, "w/0", jobs[i].state, jobs[i].finished, 0, 0, "", {}, {}));
  }
  const auto in = store->finished_between(t - 3600, t);
  ASSERT_EQ(in.size(), 2u);
  EXPECT_DOUBLE_EQ(in[0].finished_at, t - 1800);  // oldest finish first
  EXPECT_DOUBLE_EQ(in[1].finished_at, t - 30);

  const json w = api::stats_window_view(in, 3600, t);
  EXPECT_EQ(w["finished_total"], 2);
  EXPECT_EQ(w["finished"]["succeeded"], 1);
  EXPECT_EQ(w["finished"]["no_plan"], 1);
  const auto per_minute = w["throughput"]["finished"].get<std::vector<int>>();
  ASSERT_EQ(per_minute.size(), 60u);
  EXPECT_EQ(per_minute[30], 1);  // t - 1800 is minute 30 of the hour
  EXPECT_EQ(per_minute[59], 1);  // t - 30 the last
  EXPECT_EQ(std::accumulate(per_minute.begin(), per_minute.end(), 0), 2);
  EXPECT_DOUBLE_EQ(w["throughput"]["per_minute"].get<double>(), 2.0 / 60);
  // queued: 50 and 10 s; run: 50 and 60 s (nearest rank: p50 the smaller, p95 the larger).
  EXPECT_DOUBLE_EQ(w["latency"]["queued_s"]["p50"].get<double>(), 10);
  EXPECT_DOUBLE_EQ(w["latency"]["queued_s"]["p95"].get<double>(), 50);
  EXPECT_DOUBLE_EQ(w["latency"]["run_s"]["p50"].get<double>(), 50);
  EXPECT_DOUBLE_EQ(w["latency"]["run_s"]["p95"].get<double>(), 60);
  EXPECT_DOUBLE_EQ(w["latency"]["total_s"]["p95"].get<double>(), 100);
}

TEST(StatsWindow, TwoFinishedJobsAreThroughputTwoAndARestartKeepsThem) {
  TempDir dir;
  const std::string data = dir.file("data");
  std::vector<json> done;
  {
    Daemon d(data, {"--workers", "1"});
    ASSERT_NE(d.port, 0);
    for (const json& body : {json{{"figure", "cube"}}, json{{"figure", "tower"}}}) {
      const auto r = post_json(d.port, "/v1/jobs", body);
      ASSERT_EQ(r.status, 202) << r.body;
      done.push_back(wait_for_job(d.port, id_of(r)));
      ASSERT_EQ(done.back()["state"], "succeeded");
    }
    // A moved copy of the cube, answered from the cache at once: finished, but not run.
    const auto cached = post_json(d.port, "/v1/jobs", {{"shape", {{"cells", cube_cells(5, 0)}}}});
    ASSERT_EQ(cached.status, 200) << cached.body;
    ASSERT_EQ(cached.body_json()["disposition"], "cached");
    const json w = get(d.port, "/v1/stats")["window"];
    EXPECT_EQ(w["seconds"], 3600);
    EXPECT_EQ(w["finished_total"], 3);
    EXPECT_EQ(w["finished"]["succeeded"], 3);
    EXPECT_EQ(w["answered_from_cache"], 1);
    EXPECT_EQ(w["latency"]["run_s"]["samples"], 2);  // the two the worker planned
    const std::vector<double> planning = {done[0]["timings"]["planning_s"].get<double>(),
                                          done[1]["timings"]["planning_s"].get<double>()};
    EXPECT_NEAR(w["latency"]["run_s"]["p50"].get<double>(),
                *std::min_element(planning.begin(), planning.end()), 1e-6);
    EXPECT_NEAR(w["latency"]["run_s"]["p95"].get<double>(),
                *std::max_element(planning.begin(), planning.end()), 1e-6);
    ASSERT_EQ(d.terminate_and_wait(20), 0);
  }
  Daemon again(data, {"--workers", "1"});
  ASSERT_NE(again.port, 0);
  const auto r = http(again.port, "GET", "/v1/stats?window=600");
  ASSERT_EQ(r.status, 200) << r.body;
  const json w = r.body_json()["window"];
  EXPECT_EQ(w["seconds"], 600);
  EXPECT_EQ(w["finished_total"], 3) << "the window comes from the store, not from counters";
  const auto per_minute = w["throughput"]["finished"].get<std::vector<int>>();
  EXPECT_EQ(per_minute.size(), 10u);
  EXPECT_EQ(std::accumulate(per_minute.begin(), per_minute.end(), 0), 3);

  for (const char* bad : {"30", "86401", "1h", ""}) {
    const auto b = http(again.port, "GET", std::string("/v1/stats?window=") + bad);
    EXPECT_EQ(b.status, 400) << bad;
    EXPECT_EQ(b.body_json()["where"], "window") << b.body;
  }
}

TEST(BulkCancel, CancelsEachJobAndSaysHowForEach) {
  TestServer::Options o;
  o.workers = 1;
  TestServer s(o);
  const auto slow = post_json(s.port, "/v1/jobs", kSlow);
  ASSERT_EQ(slow.status, 202);
  wait_running(s.port, id_of(slow));
  const auto q1 = post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"options", {{"best_k", 2}}}});
  const auto q2 = post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"options", {{"best_k", 3}}}});
  ASSERT_EQ(q1.status, 202);
  ASSERT_EQ(q2.status, 202);
  const std::string unknown = "j_00000000000000ff";
  const json ids = {id_of(q1), id_of(q2), id_of(slow), unknown};

  const auto r = post_json(s.port, "/v1/jobs:cancel", {{"ids", ids}});
  ASSERT_EQ(r.status, 200) << r.body;
  const json b = r.body_json();
  ASSERT_EQ(b["results"].size(), 4u);
  const char* results[] = {"cancelled", "cancelled", "requested", "not_found"};
  const int statuses[] = {200, 200, 202, 404};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(b["results"][i]["id"], ids[i]);
    EXPECT_EQ(b["results"][i]["result"], results[i]);
    EXPECT_EQ(b["results"][i]["status"], statuses[i]);
  }
  EXPECT_EQ(b["counts"]["cancelled"], 2);
  EXPECT_EQ(b["counts"]["requested"], 1);
  EXPECT_EQ(b["counts"]["not_found"], 1);
  // Read back: both queued jobs are cancelled; the running one stops at the planner's next check.
  EXPECT_EQ(get(s.port, "/v1/jobs/" + id_of(q1))["state"], "cancelled");
  EXPECT_EQ(get(s.port, "/v1/jobs/" + id_of(q2))["state"], "cancelled");
  EXPECT_EQ(wait_for_job(s.port, id_of(slow), 60)["state"], "cancelled");

  // Again: each has finished now.
  const json again = post_json(s.port, "/v1/jobs:cancel", {{"ids", {id_of(q1)}}}).body_json();
  EXPECT_EQ(again["results"][0]["result"], "finished");
  EXPECT_EQ(again["results"][0]["status"], 409);
  EXPECT_EQ(again["results"][0]["state"], "cancelled");
}

TEST(BulkCancel, BadBodiesAreRefusedNamingThePlace) {
  TestServer::Options o;
  o.workers = 0;
  TestServer s(o);
  const auto q = post_json(s.port, "/v1/jobs", {{"figure", "cube"}});
  const std::string id = id_of(q);
  const std::vector<std::pair<json, std::pair<std::string, std::string>>> cases = {
      {json{{"ids", json::array()}}, {"empty", "ids"}},
      {json{{"ids", id}}, {"wrong_type", "ids"}},
      {json{{"ids", {id, "x"}}}, {"bad_job_id", "ids[1]"}},
      {json{{"ids", {id, 7}}}, {"bad_job_id", "ids[1]"}},
      {json{{"ids", {id, id}}}, {"duplicate_id", "ids[1]"}},
      {json{{"id", {id}}}, {"missing_key", "ids"}},
      {json{{"ids", {id}}, {"force", true}}, {"unknown_key", "force"}},
  };
  for (const auto& [body, expected] : cases) {
    const auto r = post_json(s.port, "/v1/jobs:cancel", body);
    EXPECT_EQ(r.status, 400) << body.dump();
    EXPECT_EQ(r.body_json()["code"], expected.first) << r.body;
    EXPECT_EQ(r.body_json()["where"], expected.second) << r.body;
  }
  json many = json::array();
  for (int i = 0; i < 501; ++i) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "j_%016x", i);
    many.push_back(buf);
  }
  EXPECT_EQ(post_json(s.port, "/v1/jobs:cancel", {{"ids", many}}).body_json()["code"], "too_many");
  EXPECT_EQ(http(s.port, "POST", "/v1/jobs:cancel", "{\"ids\": [\"" + id + "\"]}").status, 415);
  EXPECT_EQ(http(s.port, "GET", "/v1/jobs:cancel").status, 405);
  // Nothing above cancelled the job.
  EXPECT_EQ(get(s.port, "/v1/jobs/" + id)["state"], "queued");
}

TEST(BulkCancel, NeedsTheTokenLikeEveryWrite) {
  TestServer::Options o;
  o.workers = 0;
  o.token = "t0ken";
  TestServer s(o);
  const auto q =
      post_json(s.port, "/v1/jobs", {{"figure", "cube"}}, {{"Authorization", "Bearer t0ken"}});
  ASSERT_EQ(q.status, 202);
  const json body = {{"ids", {id_of(q)}}};
  EXPECT_EQ(post_json(s.port, "/v1/jobs:cancel", body).status, 401);
  EXPECT_EQ(get(s.port, "/v1/jobs/" + id_of(q))["state"], "queued");
  EXPECT_EQ(post_json(s.port, "/v1/jobs:cancel", body, {{"Authorization", "Bearer t0ken"}}).status,
            200);
  EXPECT_EQ(get(s.port, "/v1/jobs/" + id_of(q))["state"], "cancelled");
}

// The request as a body, posted again, is the same request: the same job comes back.
TEST(JobRequest, PostedAgainItIsTheSameJob) {
  TestServer s;
  const std::vector<std::pair<json, json>> cases = {
      {json{{"figure", "cube"}}, json{{"figure", "cube"}}},
      {json{{"figure", "tower"}, {"parts", "soma"}}, json{{"figure", "tower"}}},
      {json{{"shape", {{"cells", cube_cells(4, 0)}}},
            {"name", "lab cube"},
            {"robot", {{"max_manipulations", 1}, {"allow_tilt", false}}},
            {"options", {{"best_k", 2}, {"deadline_s", 30}}}},
       json{{"shape", {{"cells", cube_cells(4, 0)}}},
            {"name", "lab cube"},
            {"robot", {{"max_manipulations", 1}, {"allow_tilt", false}}},
            {"options", {{"best_k", 2}, {"deadline_s", 30}}}}},
      {json{{"figure", "cube"}, {"layout", "advise"}},
       json{{"figure", "cube"}, {"layout", "advise"}}},
  };
  for (const auto& [submitted, expected] : cases) {
    const auto r = post_json(s.port, "/v1/jobs", submitted);
    ASSERT_TRUE(r.status == 202 || r.status == 200) << r.body;
    const std::string id = id_of(r);
    const json job = get(s.port, "/v1/jobs/" + id);
    EXPECT_EQ(job["links"]["request"], "/v1/jobs/" + id + "/request");
    const auto req = http(s.port, "GET", "/v1/jobs/" + id + "/request");
    ASSERT_EQ(req.status, 200) << req.body;
    json got = req.body_json();
    // Cells come back sorted, as stored: compare them as sets.
    if (got.contains("shape")) {
      auto a = got["shape"]["cells"].get<std::vector<std::vector<int>>>();
      auto e = expected["shape"]["cells"].get<std::vector<std::vector<int>>>();
      std::sort(a.begin(), a.end());
      std::sort(e.begin(), e.end());
      EXPECT_EQ(a, e);
      got["shape"]["cells"] = expected["shape"]["cells"];
    }
    EXPECT_EQ(got, expected) << submitted.dump();
    const auto again = post_json(s.port, "/v1/jobs", req.body_json());
    EXPECT_EQ(again.status, 200) << again.body;
    EXPECT_EQ(again.body_json()["disposition"], "existing") << submitted.dump();
    EXPECT_EQ(id_of(again), id) << submitted.dump();
  }
  EXPECT_EQ(http(s.port, "GET", "/v1/jobs/j_00000000000000ff/request").status, 404);
}

}  // namespace
}  // namespace somaplan::test
