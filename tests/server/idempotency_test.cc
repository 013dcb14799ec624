// Issue 12 item 15: an Idempotency-Key is recorded whatever the answer (created, existing,
// cached, an input error), so reusing it with another body is 409, never a new job; unknown
// query parameters are 400 naming them.
#include <gtest/gtest.h>

#include "support.h"

namespace somaplan::test {
namespace {

std::string code_of(const HttpResult& r) {
  const json b = r.body_json();
  return b.is_object() && b.contains("error") ? b["error"].value("code", "") : "";
}

json cube(int best_k) {
  return {{"figure", "cube"}, {"options", {{"best_k", best_k}}}};
}

TEST(Idempotency, KeyIsRecordedWhenTheAnswerIsAnExistingJob) {
  TestServer::Options o;
  o.workers = 0;
  TestServer s(o);
  const auto first = post_json(s.port, "/v1/jobs", cube(3));
  ASSERT_EQ(first.status, 202);
  const std::map<std::string, std::string> key = {{"Idempotency-Key", "k-existing"}};
  const auto same = post_json(s.port, "/v1/jobs", cube(3), key);
  ASSERT_EQ(same.status, 200);
  EXPECT_EQ(same.body_json()["disposition"], "existing");
  const auto replay = post_json(s.port, "/v1/jobs", cube(3), key);
  EXPECT_EQ(replay.status, 200);
  EXPECT_EQ(replay.body_json()["disposition"], "idempotent_replay");
  EXPECT_EQ(replay.body_json()["id"], first.body_json()["id"]);
  const auto other = post_json(s.port, "/v1/jobs", cube(4), key);
  EXPECT_EQ(other.status, 409) << other.body;
  EXPECT_EQ(code_of(other), "idempotency_conflict");
  EXPECT_EQ(http(s.port, "GET", "/v1/stats").body_json()["jobs"]["queued"], 1) << "no new job";
}

TEST(Idempotency, KeyIsRecordedWhenTheAnswerIsCached) {
  TestServer s;
  const json done = wait_for_job(s.port, post_json(s.port, "/v1/jobs", cube(1)).body_json()["id"]);
  ASSERT_EQ(done["state"], "succeeded");
  const std::map<std::string, std::string> key = {{"Idempotency-Key", "k-cached"}};
  json moved = {{"shape", {{"cells", cube_cells(7, 7)}}}};
  const auto cached = post_json(s.port, "/v1/jobs", moved, key);
  ASSERT_EQ(cached.status, 200) << cached.body;
  EXPECT_EQ(cached.body_json()["disposition"], "cached");
  const auto other = post_json(s.port, "/v1/jobs", cube(2), key);
  EXPECT_EQ(other.status, 409) << other.body;
}

TEST(Idempotency, KeyIsRecordedWhenTheAnswerIsAnError) {
  TestServer::Options o;
  o.workers = 0;
  TestServer s(o);
  const std::map<std::string, std::string> key = {{"Idempotency-Key", "k-error"}};
  const json bad = {{"figure", "no-such-figure"}};
  const auto e1 = post_json(s.port, "/v1/jobs", bad, key);
  ASSERT_EQ(e1.status, 400);
  const auto e2 = post_json(s.port, "/v1/jobs", bad, key);
  EXPECT_EQ(e2.status, 400) << "the same body gets the same answer";
  EXPECT_EQ(code_of(e2), code_of(e1));
  const auto other = post_json(s.port, "/v1/jobs", cube(1), key);
  EXPECT_EQ(other.status, 409) << other.body;
  EXPECT_EQ(code_of(other), "idempotency_conflict");
  EXPECT_EQ(http(s.port, "GET", "/v1/stats").body_json()["jobs"]["queued"], 0) << "no job made";
}

TEST(QueryParameters, UnknownOnesAre400NamingThem) {
  TestServer s;
  const auto r = http(s.port, "GET", "/v1/jobs?shape_hash=abc&limit=5");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(code_of(r), "unknown_query_parameter");
  EXPECT_EQ(r.body_json()["error"]["details"]["where"], "shape_hash");
  EXPECT_NE(r.body_json()["error"]["message"].get<std::string>().find("shape_hash"),
            std::string::npos);
  EXPECT_EQ(http(s.port, "GET", "/v1/stats?verbose=1").status, 400);
  EXPECT_EQ(http(s.port, "GET", "/v1/jobs?state=queued&limit=5").status, 200);
  EXPECT_EQ(http(s.port, "GET", "/healthz").status, 200);
}

}  // namespace
}  // namespace somaplan::test
