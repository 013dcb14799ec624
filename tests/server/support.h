// Test support: temporary folders, a small synchronous HTTP client (Beast), raw sockets for
// hostile clients, an in-process server on an ephemeral port, and the daemon as a subprocess.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process.h"
#include "somaplan/server/engine.h"
#include "somaplan/server/http_listener.h"
#include "somaplan/server/request_handler.h"
#include "somaplan/storage/store.h"
#include "time_scale.h"

namespace somaplan::test {

using nlohmann::json;

struct TempDir {
  TempDir();
  ~TempDir();
  std::string path;
  std::string file(const std::string& name) const { return path + "/" + name; }
};

struct HttpResult {
  int status = 0;                              // 0: no answer (connection failed or closed)
  std::map<std::string, std::string> headers;  // lower-cased names
  std::string body;
  json body_json() const { return json::parse(body, nullptr, false); }
  std::string header(const std::string& name) const {
    auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

// One request on a fresh connection.
HttpResult http(uint16_t port, const std::string& method, const std::string& target,
                const std::string& body = "",
                const std::map<std::string, std::string>& headers = {});
HttpResult post_json(uint16_t port, const std::string& target, const json& body,
                     const std::map<std::string, std::string>& headers = {});

// Writes bytes to a fresh connection and reads until the server closes it, timeout_s passes, or
// (unless until_close) one whole response with a Content-Length has arrived. Returns what was
// read ("" when nothing).
std::string raw_exchange(uint16_t port, const std::string& bytes, double timeout_s = 5,
                         bool until_close = false);
// Status of the first response in raw text ("HTTP/1.1 413 ..." -> 413), 0 when none.
int raw_status(const std::string& response);

// Polls GET /v1/jobs/{id} until a terminal state or timeout; returns the last job view.
json wait_for_job(uint16_t port, const std::string& id, double timeout_s = 30);
// Polls pred every 20 ms until it holds or timeout_s times time_scale() (time_scale.h: more
// under the sanitizers) have passed; returns pred's last value.
bool wait_until(const std::function<bool()>& pred, double timeout_s);

// The cube (27 cells, 3x3x3) at an offset, as request cells.
json cube_cells(int dx = 0, int dy = 0);
// A job that keeps a worker busy for minutes, for cases that need one running or one queued
// behind it: the 4x4x4 box filled with 16 identical L-tetracubes, complete search (millions of
// solutions; a first plan within seconds, then on to the deadline). The Bedlam cube's complete
// search served here until it came down to seconds (issue 13). tests/dashboard's SLOW_JOB is
// the same job.
json slow_job();
// A 3x3x3-volume shape that is not symmetric under vertical turns: the cube's cells
// (turned quarter_turns about +z, moved by dx, dy) -- used for moved-copy tests where the
// original must be recognisable.
json turned_cells(const json& cells, int quarter_turns, int dx, int dy);

// The engine, API and listener in this process on 127.0.0.1:0 with a database in a temp dir.
struct TestServer {
  struct Options {
    int workers = 2;
    int max_queued = 1000;
    std::string token;
    bool auth_reads = false;
    std::string cors_origin;  // "" = same-origin only (the daemon's default)
    std::string dashboard_dir;
    size_t body_limit = 1 << 20;
    size_t header_limit = 16 * 1024;
    double request_timeout_s = 10;
  };
  TestServer() : TestServer(Options{}) {}
  explicit TestServer(const Options& options);
  ~TestServer();

  TempDir dir;
  std::unique_ptr<storage::Store> store;
  std::unique_ptr<server::Engine> engine;
  std::unique_ptr<server::RequestHandler> api;
  std::unique_ptr<server::HttpListener> listener;
  uint16_t port = 0;
};

// The real somaplan-daemon binary as a child process.
struct Daemon {
  Daemon(const std::string& data_dir, const std::vector<std::string>& extra_args = {});
  ~Daemon();                                 // SIGKILL if still running
  void kill_hard();                          // SIGKILL and reap
  int terminate_and_wait(double timeout_s);  // SIGTERM; exit status, or -1 on timeout
  bool running();
  void signal(int sig) { child->signal(sig); }
  std::unique_ptr<testing::Child> child;
  uint16_t port = 0;
  std::string log;  // path of its stderr/stdout
};

std::string daemon_binary();
std::string source_dir();

}  // namespace somaplan::test
