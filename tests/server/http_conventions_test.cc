// Issue 12 item 16: HTTP conventions for curl and scripts. Errors are RFC 9457 problem details
// (code and where as extension members); plans and VAL II programs are immutable (strong ETag,
// Cache-Control immutable, If-None-Match -> 304) and carry an RFC 9530 Content-Digest exposed to
// browsers; the OpenAPI file is served at /v1/openapi.json.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "somaplan/api/sha256.h"
#include "support.h"

namespace somaplan::test {
namespace {

TEST(HttpConventions, ErrorsAreProblemDetails) {
  TestServer s;
  const auto r =
      post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"robot", {{"cubit_mm", 1e308}}}});
  ASSERT_EQ(r.status, 400);
  EXPECT_EQ(r.header("content-type"), "application/problem+json");
  const json b = r.body_json();
  EXPECT_EQ(b["type"], "about:blank");
  EXPECT_EQ(b["title"], "Bad Request");
  EXPECT_EQ(b["status"], 400);
  EXPECT_EQ(b["code"], "out_of_range");
  EXPECT_EQ(b["where"], "robot.cubit_mm");
  EXPECT_NE(b["detail"].get<std::string>().find("robot.cubit_mm"), std::string::npos);
  const auto nf = http(s.port, "GET", "/v1/jobs/j_0000000000000000");
  EXPECT_EQ(nf.status, 404);
  EXPECT_EQ(nf.header("content-type"), "application/problem+json");
  EXPECT_EQ(nf.body_json()["status"], 404);
  EXPECT_EQ(nf.body_json()["code"], "job_not_found");
}

// A stored base64 digest back to hex, to compare with the body's SHA-256.
std::string b64_to_hex(const std::string& b64) {
  static const std::string alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string hex;
  int bits = 0, value = 0;
  for (char c : b64) {
    if (c == '=') break;
    value = (value << 6) | static_cast<int>(alphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      char buf[3];
      std::snprintf(buf, sizeof buf, "%02x", (value >> bits) & 0xff);
      hex += buf;
    }
  }
  return hex;
}

TEST(HttpConventions, PlansAndProgramsAreImmutableWithETagAndContentDigest) {
  TestServer::Options o;
  o.cors_origin = "http://localhost:5173";
  TestServer s(o);
  const json job =
      wait_for_job(s.port, post_json(s.port, "/v1/jobs", {{"figure", "cube"}}).body_json()["id"]);
  ASSERT_EQ(job["state"], "succeeded");
  const std::string id = job["plans"][0];
  for (const std::string& target : {"/v1/plans/" + id, "/v1/plans/" + id + "/val2",
                                    "/v1/plans/" + id + "/val2?format=module"}) {
    const auto r = http(s.port, "GET", target, "", {{"Origin", "http://localhost:5173"}});
    ASSERT_EQ(r.status, 200) << target;
    const std::string hex = api::sha256_hex(r.body);
    EXPECT_EQ(r.header("etag"), "\"" + hex + "\"") << target;
    EXPECT_NE(r.header("cache-control").find("immutable"), std::string::npos) << target;
    const std::string digest = r.header("content-digest");
    ASSERT_EQ(digest.rfind("sha-256=:", 0), 0u) << digest;
    EXPECT_EQ(b64_to_hex(digest.substr(9, digest.size() - 10)), hex) << target;
    EXPECT_NE(r.header("access-control-expose-headers").find("Content-Digest"), std::string::npos);
    EXPECT_NE(r.header("access-control-expose-headers").find("ETag"), std::string::npos);
    const auto again = http(s.port, "GET", target, "", {{"If-None-Match", r.header("etag")}});
    EXPECT_EQ(again.status, 304) << target;
    EXPECT_TRUE(again.body.empty());
    EXPECT_EQ(again.header("etag"), r.header("etag"));
    EXPECT_EQ(http(s.port, "GET", target, "", {{"If-None-Match", "\"other\""}}).status, 200);
  }
}

TEST(HttpConventions, TheOpenApiFileIsServed) {
  TestServer s;
  const auto r = http(s.port, "GET", "/v1/openapi.json");
  ASSERT_EQ(r.status, 200);
  std::ifstream in(source_dir() + "/docs/openapi.json");
  std::stringstream file;
  file << in.rdbuf();
  EXPECT_EQ(r.body, file.str()) << "the daemon serves the file as it is in docs/";
  EXPECT_EQ(r.header("content-type"), "application/json");
  EXPECT_EQ(
      http(s.port, "GET", "/v1/openapi.json", "", {{"If-None-Match", r.header("etag")}}).status,
      304);
}

TEST(HttpConventions, LongPollReturnsWhenTheStateChanges) {
  TestServer::Options o;
  o.workers = 0;  // the job stays queued until it is cancelled
  TestServer s(o);
  const std::string id = post_json(s.port, "/v1/jobs", {{"figure", "cube"}}).body_json()["id"];
  // Nothing changes: the answer comes at the end of the wait, still queued.
  auto t0 = std::chrono::steady_clock::now();
  const auto idle = http(s.port, "GET", "/v1/jobs/" + id + "?wait=0.5");
  const double idle_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(idle.status, 200);
  EXPECT_EQ(idle.body_json()["state"], "queued");
  EXPECT_GE(idle_s, 0.45);
  EXPECT_LT(idle_s, 3.0);
  // A cancel during the wait ends it early with the new state.
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    http(s.port, "DELETE", "/v1/jobs/" + id);
  });
  t0 = std::chrono::steady_clock::now();
  const auto changed = http(s.port, "GET", "/v1/jobs/" + id + "?wait=20");
  const double changed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  canceller.join();
  EXPECT_EQ(changed.body_json()["state"], "cancelled");
  EXPECT_LT(changed_s, 10.0) << "returned at the change, not at the end of the wait";
  // Other requests are answered while polls wait (no I/O thread is held).
  EXPECT_EQ(http(s.port, "GET", "/v1/jobs/" + id + "?wait=61").status, 400);
}

}  // namespace
}  // namespace somaplan::test
