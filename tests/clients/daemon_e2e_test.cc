// The chain from the daemon: submit a figure over HTTP, wait for the plan, fetch it with
// somaplan-client (digest checked when the daemon sends one), stream it over a pty and over TCP
// to adept-sim, EXECUTE, and compare the assembled shape with the figure.
// Skipped (and saying so) only when this build has no somaplan-daemon target.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "client/fetch.h"
#include "client/http.h"
#include "process.h"
#include "somaplan/geometry/geometry.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"
#include "somaplan/api/sha256.h"

namespace {

using somaplan::testing::bin;
using somaplan::testing::Child;
using somaplan::testing::Result;
using somaplan::testing::run;
using somaplan::testing::slurp;
using namespace std::chrono_literals;
namespace cl = somaplan::client;

std::string dir() {
  static std::string d = [] {
    std::string p = ::testing::TempDir() + "/clients_daemon_" + std::to_string(::getpid());
    std::filesystem::create_directories(p);
    return p;
  }();
  return d;
}

somaplan::Cells assembled_from(const std::string& out) {
  std::istringstream in(out);
  std::string line, text;
  bool on = false;
  while (std::getline(in, line)) {
    if (line.rfind("Assembled:", 0) == 0) {
      on = true;
      continue;
    }
    if (!on) continue;
    if (line == "Program completed") break;
    if (line.rfind("z = ", 0) == 0) {
      if (!text.empty()) text += "\n";
      continue;
    }
    text += line + "\n";
  }
  return text.empty() ? somaplan::Cells{}
                      : somaplan::normalize(somaplan::parse_shape_text(text).cells);
}

class Daemon : public ::testing::Test {
 protected:
  void SetUp() override {
#if !SOMAPLAN_HAVE_DAEMON
    GTEST_SKIP() << "this build has no somaplan-daemon target";
#endif
    const std::string port_file = dir() + "/port";
    std::filesystem::remove(port_file);
    daemon_ = std::make_unique<Child>(
        std::vector<std::string>{bin("somaplan-daemon"), "--port", "0", "--port-file", port_file,
                                 "--data-dir", dir() + "/data", "--token", token_},
        dir() + "/daemon", false);
    for (int i = 0; i < 500 && slurp(port_file).empty(); ++i) std::this_thread::sleep_for(10ms);
    std::string port = slurp(port_file);
    ASSERT_FALSE(port.empty()) << slurp(dir() + "/daemon.err");
    while (!port.empty() && std::isspace(static_cast<unsigned char>(port.back()))) port.pop_back();
    server_ = "http://127.0.0.1:" + port;
  }

  // Submits {"figure": name} and returns the job id.
  std::string submit(const std::string& figure) {
    cl::HttpResponse r =
        cl::http_request(cl::parse_server_url(server_), "POST", "/v1/jobs", token_,
                         nlohmann::json{{"figure", figure}}.dump(), "application/json");
    EXPECT_TRUE(r.status == 202 || r.status == 200) << r.status << " " << r.body;
    return nlohmann::json::parse(r.body).value("id", "");
  }

  std::unique_ptr<Child> daemon_;
  std::string server_;
  std::string token_ = "clients-test-token";
};

TEST_F(Daemon, FigureFromTheDaemonIsAssembledOverPtyAndTcp) {
  const std::string job = submit("cube");
  ASSERT_FALSE(job.empty());
  Child sim({bin("adept-sim"), "--pty-link", dir() + "/tty", "--tcp-port", "0"}, dir() + "/sim",
            true);
  const std::string port = sim.line_starting("tcp-port: ", 5s);
  ASSERT_FALSE(port.empty());
  ASSERT_FALSE(sim.line_starting("pty: ", 5s).empty());

  const std::string saved = dir() + "/cube.v2";
  Result pty = run({bin("somaplan-client"), "--server", server_, "--token", token_, "--job", job,
                    "--wait", "60", "--out", saved, "--device", dir() + "/tty", "--execute"},
                   dir() + "/client_pty", 90s);
  ASSERT_EQ(pty.status, 0) << pty.err << pty.out;
  EXPECT_EQ(assembled_from(pty.out),
            somaplan::normalize(somaplan::find_figure("cube")->shape.cells))
      << pty.out;
  // The digest: verified when the daemon sends one, a warning naming the hash until it does.
  const std::string sha = somaplan::api::sha256_hex(slurp(saved));
  EXPECT_TRUE(pty.err.find("SHA-256 verified via ") != std::string::npos ||
              pty.err.find("SHA-256 of the program is " + sha + " (not verified)") !=
                  std::string::npos)
      << pty.err;

  // By plan id over TCP (the plan id from the job).
  cl::HttpResponse j =
      cl::http_request(cl::parse_server_url(server_), "GET", "/v1/jobs/" + job, token_);
  const auto plans = nlohmann::json::parse(j.body)["plans"];
  ASSERT_TRUE(plans.is_array() && !plans.empty()) << j.body;
  Result tcp = run({bin("somaplan-client"), "--server", server_, "--token", token_, "--plan",
                    plans[0].get<std::string>(), "--tcp", "127.0.0.1:" + port, "--execute"},
                   dir() + "/client_tcp", 90s);
  ASSERT_EQ(tcp.status, 0) << tcp.err << tcp.out;
  EXPECT_EQ(assembled_from(tcp.out),
            somaplan::normalize(somaplan::find_figure("cube")->shape.cells));

  // By shape hash and the cell's cubit (the default robot's): the same bytes as by job.
  const std::string hash = nlohmann::json::parse(j.body).value("shape_hash", "");
  ASSERT_FALSE(hash.empty()) << j.body;
  const std::string by_shape = dir() + "/by_shape.v2";
  Result shape = run({bin("somaplan-client"), "--server", server_, "--token", token_, "--shape",
                      hash, "--cubit-mm", "25.4", "--out", by_shape},
                     dir() + "/client_shape", 30s);
  ASSERT_EQ(shape.status, 0) << shape.err;
  EXPECT_EQ(slurp(by_shape), slurp(saved));
}

TEST_F(Daemon, UnknownPlanIsAFetchFailure) {
  Result r = run({bin("somaplan-client"), "--server", server_, "--token", token_, "--plan",
                  "no-such-plan", "--out", dir() + "/x.v2"},
                 dir() + "/client_missing", 30s);
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("GET /v1/plans/no-such-plan/val2?format=module failed: HTTP 404"),
            std::string::npos)
      << r.err;
}

}  // namespace
