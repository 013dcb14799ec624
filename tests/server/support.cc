#include "support.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace somaplan::test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = asio::ip::tcp;

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "somaplan-srv-XXXXXX").string();
  path = mkdtemp(tmpl.data());
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

HttpResult http(uint16_t port, const std::string& method, const std::string& target,
                const std::string& body, const std::map<std::string, std::string>& headers) {
  HttpResult out;
  try {
    asio::io_context ioc;
    beast::tcp_stream stream(ioc);
    stream.expires_after(std::chrono::seconds(30));
    stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    bhttp::request<bhttp::string_body> req(bhttp::string_to_verb(method), target, 11);
    if (req.method() == bhttp::verb::unknown) req.method_string(method);
    req.set(bhttp::field::host, "127.0.0.1");
    for (const auto& [k, v] : headers) req.set(k, v);
    req.body() = body;
    if (!body.empty() || method == "POST") req.prepare_payload();
    bhttp::write(stream, req);
    beast::flat_buffer buffer;
    bhttp::response_parser<bhttp::string_body> parser;
    parser.body_limit(64 << 20);
    parser.skip(method == "HEAD");
    bhttp::read(stream, buffer, parser);
    const auto& res = parser.get();
    out.status = res.result_int();
    for (const auto& f : res) {
      std::string name(f.name_string());
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      out.headers[name] = std::string(f.value());
    }
    out.body = res.body();
    beast::error_code ec;
    stream.socket().shutdown(tcp::socket::shutdown_both, ec);
  } catch (const std::exception&) {
    out.status = 0;
  }
  return out;
}

HttpResult post_json(uint16_t port, const std::string& target, const json& body,
                     const std::map<std::string, std::string>& headers) {
  auto h = headers;
  h.emplace("Content-Type", "application/json");
  return http(port, "POST", target, body.dump(), h);
}

namespace {

// Whether text holds a whole response with a Content-Length body (then there is no need to wait
// for the server to close).
bool response_complete(const std::string& text) {
  const size_t end = text.find("\r\n\r\n");
  if (end == std::string::npos) return false;
  std::string head = text.substr(0, end);
  for (char& c : head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const size_t cl = head.find("\r\ncontent-length:");
  if (cl == std::string::npos) return false;
  const size_t length = std::strtoul(head.c_str() + cl + 18, nullptr, 10);
  return text.size() >= end + 4 + length;
}

}  // namespace

std::string raw_exchange(uint16_t port, const std::string& bytes, double timeout_s,
                         bool until_close) {
  std::string out;
  try {
    asio::io_context ioc;
    tcp::socket s(ioc);
    s.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    beast::error_code ec;
    asio::write(s, asio::buffer(bytes), ec);
    // Read with a deadline: poll the socket in small steps.
    const int fd = s.native_handle();
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    char buf[8192];
    while (std::chrono::steady_clock::now() < until) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n > 0) {
        out.append(buf, static_cast<size_t>(n));
        if (!until_close && response_complete(out)) break;
      } else if (n == 0) {
        break;  // closed
      } else if (errno == EAGAIN || errno == EWOULDBLOCK) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      } else {
        break;  // reset
      }
    }
  } catch (const std::exception&) {
  }
  return out;
}

int raw_status(const std::string& response) {
  if (response.rfind("HTTP/1.", 0) != 0 || response.size() < 12) return 0;
  return std::atoi(response.substr(9, 3).c_str());
}

bool wait_until(const std::function<bool()>& pred, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration<double>(timeout_s * somaplan::testing::time_scale());
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

json wait_for_job(uint16_t port, const std::string& id, double timeout_s) {
  json last;
  wait_until(
      [&] {
        const auto r = http(port, "GET", "/v1/jobs/" + id);
        if (r.status != 200) return false;
        last = r.body_json();
        return storage::is_terminal_state(last.value("state", ""));
      },
      timeout_s);
  return last;
}

json cube_cells(int dx, int dy) {
  json cells = json::array();
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) cells.push_back({x + dx, y + dy, z});
  return cells;
}

json slow_job() {
  json cells = json::array();
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) cells.push_back({x, y, z});
  json parts = json::object();
  for (int i = 1; i <= 16; ++i)
    parts["ell" + std::to_string(i)] = json::array({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}});
  return {{"shape", {{"cells", cells}}},
          {"name", "slow box of ells"},
          {"parts", {{"parts", parts}}},
          {"options", {{"boredom", false}}}};
}

json turned_cells(const json& cells, int quarter_turns, int dx, int dy) {
  json out = json::array();
  for (const auto& c : cells) {
    int x = c[0], y = c[1];
    for (int i = 0; i < quarter_turns; ++i) {
      const int t = x;
      x = -y;
      y = t;
    }
    out.push_back({x + dx, y + dy, c[2].get<int>()});
  }
  return out;
}

TestServer::TestServer(const Options& o) {
  store = storage::Store::open(dir.file("test.db"));
  server::EngineConfig ec;
  ec.workers = o.workers;
  ec.max_queued = o.max_queued;
  // Every request of an in-process test comes from one address: let it fill the queue (the
  // fair share per client is tested against the daemon, tests/server/load_test.cc).
  ec.client_share = 1;
  ec.heartbeat_s = 0.05;
  ec.worker_name = "test";
  engine = std::make_unique<server::Engine>(*store, ec);
  server::HandlerConfig ac;
  ac.token = o.token;
  ac.auth_reads = o.auth_reads;
  ac.cors_origin = o.cors_origin;
  ac.dashboard_dir = o.dashboard_dir;
  ac.body_limit = o.body_limit;
  api = std::make_unique<server::RequestHandler>(*engine, ac);
  server::ListenerConfig lc;
  lc.port = 0;
  lc.io_threads = 2;
  lc.body_limit = o.body_limit;
  lc.header_limit = o.header_limit;
  lc.request_timeout_s = o.request_timeout_s;
  lc.idle_timeout_s = o.request_timeout_s;
  listener = std::make_unique<server::HttpListener>(*api, lc);
  engine->start();
  port = listener->start();
}

TestServer::~TestServer() {
  listener->stop();
  engine->drain(0);
}

std::string daemon_binary() {
  return std::string(SOMAPLAN_BIN_DIR) + "/somaplan-daemon";
}
std::string source_dir() {
  return SOMAPLAN_SOURCE_DIR;
}

Daemon::Daemon(const std::string& data_dir, const std::vector<std::string>& extra_args) {
  const std::string port_file = data_dir + "/port";
  std::filesystem::create_directories(data_dir);
  std::filesystem::remove(port_file);
  log = data_dir + "/daemon.log";
  std::vector<std::string> args = {daemon_binary(), "--port",      "0",
                                   "--data-dir",    data_dir,      "--port-file",
                                   port_file,       "--log-level", "debug"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  testing::SpawnOptions to_log;
  to_log.out = testing::Output::append;  // stdout and stderr, across restarts on one data dir
  to_log.log = log;
  child = std::make_unique<testing::Child>(args, data_dir + "/daemon", to_log);
  wait_until(
      [&] {
        std::ifstream in(port_file);
        int p = 0;
        if (in >> p && p > 0) port = static_cast<uint16_t>(p);
        return port != 0 || !running();
      },
      20);
}

bool Daemon::running() {
  return child->running();
}

void Daemon::kill_hard() {
  child->kill_hard();
}

int Daemon::terminate_and_wait(double timeout_s) {
  if (!child->running()) return -1;
  child->signal(SIGTERM);
  if (!wait_until([&] { return !child->running(); }, timeout_s)) return -1;
  return child->exit_status_or(-1);
}

Daemon::~Daemon() {
  kill_hard();
}

}  // namespace somaplan::test
