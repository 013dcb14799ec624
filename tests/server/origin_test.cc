// Issue 12 item 10: who may talk to the daemon. Same-origin by default (no
// Access-Control-Allow-Origin unless --cors-origin names the origin), the Host header checked
// (DNS rebinding), and no non-loopback bind without a token unless --insecure.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "somaplan/server/config.h"
#include "support.h"

namespace somaplan::test {
namespace {

TEST(Origin, SameOriginByDefaultAndOnlyNamedOriginsOtherwise) {
  TestServer s;
  const auto r = http(s.port, "GET", "/v1/stats", "", {{"Origin", "http://evil.example"}});
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.header("access-control-allow-origin"), "") << "any page could read the answer";

  TestServer::Options o;
  o.cors_origin = "http://lab.example:5173, http://localhost:5173";
  TestServer named(o);
  const auto ok = http(named.port, "GET", "/v1/stats", "", {{"Origin", "http://localhost:5173"}});
  EXPECT_EQ(ok.header("access-control-allow-origin"), "http://localhost:5173");
  EXPECT_NE(ok.header("vary").find("Origin"), std::string::npos);
  const auto other = http(named.port, "GET", "/v1/stats", "", {{"Origin", "http://evil.example"}});
  EXPECT_EQ(other.header("access-control-allow-origin"), "");
}

TEST(Origin, HostHeaderNamingAnotherHostIs421) {
  TestServer s;
  const std::string port = std::to_string(s.port);
  for (const std::string& host :
       std::vector<std::string>{"evil.example", "evil.example:" + port, "localhost.evil.example"}) {
    const auto r = http(s.port, "GET", "/v1/stats", "", {{"Host", host}});
    EXPECT_EQ(r.status, 421) << host << ": " << r.body;
  }
  for (const std::string& host :
       std::vector<std::string>{"localhost:" + port, "127.0.0.1:" + port, "[::1]:" + port,
                                "LOCALHOST", "dash.localhost"}) {
    const auto r = http(s.port, "GET", "/v1/stats", "", {{"Host", host}});
    EXPECT_EQ(r.status, 200) << host << ": " << r.body;
  }
  EXPECT_TRUE(server::host_allowed("lab-pc:8420", "lab-pc, lab-pc.local"));
  EXPECT_FALSE(server::host_allowed("lab-pc.evil:8420", "lab-pc"));
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Origin, NonLoopbackBindNeedsATokenOrInsecure) {
  TempDir dir;
  const std::string log = dir.file("log");
  const int rc = std::system((daemon_binary() + " --bind 0.0.0.0 --port 0 --data-dir " +
                              dir.file("data") + " > " + log + " 2>&1")
                                 .c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2) << read_file(log);
  EXPECT_NE(read_file(log).find("--token"), std::string::npos) << read_file(log);
  EXPECT_NO_THROW(server::load_config(
      4, std::vector<const char*>{"d", "--bind", "0.0.0.0", "--insecure"}.data(), {}));
  EXPECT_NO_THROW(server::load_config(
      5, std::vector<const char*>{"d", "--bind", "0.0.0.0", "--token", "t"}.data(), {}));
  EXPECT_NO_THROW(
      server::load_config(3, std::vector<const char*>{"d", "--bind", "::1"}.data(), {}));
  Daemon d(dir.file("data2"), {"--bind", "0.0.0.0", "--insecure"});
  EXPECT_EQ(http(d.port, "GET", "/healthz").status, 200);
}

}  // namespace
}  // namespace somaplan::test
