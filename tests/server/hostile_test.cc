// Malformed and hostile requests: each gets the right 4xx, and the daemon keeps answering.
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <boost/asio.hpp>
#include <thread>

#include "support.h"

namespace somaplan::test {
namespace {

std::string post_raw(const std::string& body, const std::string& type = "application/json") {
  return "POST /v1/jobs HTTP/1.1\r\nHost: localhost\r\nContent-Type: " + type +
         "\r\nContent-Length: " + std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" +
         body;
}

std::string error_code_of(const HttpResult& r) {
  const json b = r.body_json();
  return b.is_object() && b.contains("error") ? b["error"].value("code", "") : "";
}

TEST(Hostile, BodiesGet400WithTheirReason) {
  TestServer s;
  const std::string cube = "{\"figure\": \"cube\"}";
  struct Case {
    std::string body;
    std::string code;  // "" = any code
  };
  const std::vector<Case> corpus = {
      {cube.substr(0, cube.size() - 3), ""},                              // truncated
      {"", ""},                                                           // empty
      {"\xff\xfe{}", ""},                                                 // not UTF-8 JSON
      {"{\"figure\": \"cube\"} trailing", ""},                            // garbage after
      {"{\"figure\": \"cube\", \"figure\": \"cube\"}", "duplicate_key"},  // ambiguous
      {std::string(10000, '[') + std::string(10000, ']'), "too_deep"},
      {std::string(10000, '{'), "too_deep"},
      {"{\"shape\": {\"cells\": [[1e400, 0, 0]]}}", ""},
      {"{\"shape\": {\"cells\": [[123456789012345678901234567890, 0, 0]]}}", ""},
      {"{\"shape\": {\"cells\": [[-2147483649, 0, 0]]}}", ""},
      {"{\"shape\": {\"cells\": [[0.5, 0, 0]]}}", ""},
      {"{\"shape\": {\"cells\": []}}", ""},
      {"{\"shape\": {\"cells\": [[0,0,0],[5,5,5]]}}", ""},  // disconnected / volume
      {"{\"shape\": \"cube\"}", ""},
      {"{\"figure\": 7}", "wrong_type"},
      {"{\"figure\": \"cube\", \"options\": {\"best_k\": 1e30}}", ""},
      {"{\"figure\": \"cube\", \"options\": {\"solution_budget_s\": \"10\"}}", "wrong_type"},
      {"{\"figure\": \"cube\", \"parts\": {\"parts\": {\"a\": [[0,0,0],[2,0,0]]}}}", ""},
      {"{\"figure\": \"cube\", \"layout\": 5}", ""},
      {"{\"shape_text\": \"" + std::string(300 * 1024, '#') + "\"}", ""},
      {"[]", "wrong_type"},
      {"null", "wrong_type"},
      {"\"\\ud800\"", ""},
  };
  for (const Case& c : corpus) {
    const auto r = http(s.port, "POST", "/v1/jobs", c.body, {{"Content-Type", "application/json"}});
    EXPECT_EQ(r.status, 400) << c.body.substr(0, 60) << " -> " << r.body.substr(0, 200);
    EXPECT_FALSE(error_code_of(r).empty()) << r.body.substr(0, 200);
    if (!c.code.empty()) {
      EXPECT_EQ(error_code_of(r), c.code) << r.body.substr(0, 200);
    }
  }
  EXPECT_EQ(http(s.port, "GET", "/healthz").status, 200);
  EXPECT_EQ(http(s.port, "GET", "/v1/stats").body_json()["jobs"]["queued"], 0);
}

TEST(Hostile, ProtocolAbuseIsAnsweredNotDropped) {
  TestServer::Options o;
  o.body_limit = 64 * 1024;
  o.header_limit = 4096;
  TestServer s(o);
  EXPECT_EQ(raw_status(raw_exchange(s.port, "HELLO WORLD\r\n\r\n")), 400);
  EXPECT_EQ(raw_status(raw_exchange(s.port, "GET /v1/stats HTTP/1.1\r\nContent-Length: x\r\n\r\n")),
            400);
  // Declared too large: refused from the headers, before the body is read.
  EXPECT_EQ(raw_status(raw_exchange(s.port,
                                    "POST /v1/jobs HTTP/1.1\r\nHost: localhost\r\nContent-Type: "
                                    "application/json\r\nContent-Length: 99999999\r\n\r\n{")),
            413);
  // Really too large, in chunks.
  std::string chunked =
      "POST /v1/jobs HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n"
      "Transfer-Encoding: chunked\r\n\r\n";
  for (int i = 0; i < 20; ++i) chunked += "1000\r\n" + std::string(4096, ' ') + "\r\n";
  EXPECT_EQ(raw_status(raw_exchange(s.port, chunked)), 413);
  EXPECT_EQ(raw_status(raw_exchange(s.port, "GET /v1/stats HTTP/1.1\r\nHost: localhost\r\nX-A: " +
                                                std::string(10000, 'a') + "\r\n\r\n")),
            431);
  std::string many = "GET /v1/stats HTTP/1.1\r\nHost: localhost\r\n";
  for (int i = 0; i < 1500; ++i) many += "X-" + std::to_string(i) + ": y\r\n";
  EXPECT_EQ(raw_status(raw_exchange(s.port, many + "\r\n")), 431);
  EXPECT_EQ(raw_status(raw_exchange(s.port, post_raw("{}", "application/xml"))), 415);
  EXPECT_EQ(
      raw_status(raw_exchange(s.port,
                              "GET /v1/jobs/..%2f..%2fetc%2fpasswd HTTP/1.1\r\nHost: localhost\r\n"
                              "Connection: close\r\n\r\n")),
      404);
  EXPECT_EQ(raw_status(raw_exchange(s.port,
                                    "GET /../../../etc/passwd HTTP/1.1\r\nHost: localhost\r\n"
                                    "Connection: close\r\n\r\n")),
            404);
  EXPECT_EQ(raw_status(raw_exchange(s.port,
                                    "BREW /v1/jobs HTTP/1.1\r\nHost: localhost\r\n"
                                    "Connection: close\r\n\r\n")),
            405);
  EXPECT_EQ(raw_status(raw_exchange(s.port,
                                    "PATCH /v1/jobs/j_0000000000000000 HTTP/1.1\r\nHost: "
                                    "localhost\r\nConnection: close\r\n\r\n")),
            405);
  EXPECT_EQ(raw_status(raw_exchange(s.port,
                                    "GET /v1/plans/%00%ff HTTP/1.1\r\nHost: localhost\r\n"
                                    "Connection: close\r\n\r\n")),
            404);
  // Two pipelined requests in one write: both answered, in order.
  const std::string two = raw_exchange(s.port,
                                       "GET /healthz HTTP/1.1\r\nHost: localhost\r\n\r\nGET "
                                       "/v1/nothing HTTP/1.1\r\nHost: localhost\r\n"
                                       "Connection: close\r\n\r\n",
                                       5, true);
  EXPECT_EQ(raw_status(two), 200);
  EXPECT_NE(two.find("HTTP/1.1 404"), std::string::npos) << two;
  EXPECT_EQ(http(s.port, "GET", "/healthz").status, 200);
}

TEST(Hostile, SlowClientsAreCutOffAndOthersStillServed) {
  TestServer::Options o;
  o.request_timeout_s = 1.0;
  TestServer s(o);
  namespace asio = boost::asio;
  asio::io_context ioc;
  std::vector<std::unique_ptr<asio::ip::tcp::socket>> slow;
  for (int i = 0; i < 20; ++i) {  // a small slowloris: connections that never finish a request
    auto sock = std::make_unique<asio::ip::tcp::socket>(ioc);
    sock->connect({asio::ip::make_address("127.0.0.1"), s.port});
    asio::write(*sock, asio::buffer(std::string("GET /v1/stats HTTP/1.1\r\nHost: localhost\r\n")));
    slow.push_back(std::move(sock));
  }
  const auto t0 = std::chrono::steady_clock::now();
  // One byte every 200 ms on the first: trickling does not extend the deadline.
  for (int i = 0; i < 4; ++i) {
    boost::system::error_code ec;
    asio::write(*slow[0], asio::buffer(std::string("X")), ec);
    EXPECT_EQ(http(s.port, "GET", "/healthz").status, 200);  // others are served meanwhile
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  // Every slow connection is closed by the server (EOF or reset) within the timeout + slack.
  for (auto& sock : slow) {
    sock->non_blocking(true);
    bool closed = wait_until(
        [&] {
          char buf[512];
          boost::system::error_code ec;
          sock->read_some(asio::buffer(buf), ec);
          return ec && ec != asio::error::would_block;
        },
        3.0);
    EXPECT_TRUE(closed);
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 4.0);
  EXPECT_EQ(http(s.port, "GET", "/healthz").status, 200);
}

}  // namespace
}  // namespace somaplan::test
