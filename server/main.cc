// somaplan-daemon: the planning service. See docs/api.md.
//
// Start-up: settings, the database (created and migrated), the engine (orphaned jobs requeued,
// workers started), the listener. SIGTERM/SIGINT: new jobs get 503 and /readyz 503, running jobs
// get --grace seconds to finish, the rest go back to the queue, then exit 0.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "somaplan/server/config.h"
#include "somaplan/storage/store.h"
#include "somaplan/version.h"

extern char** environ;

int main(int argc, char** argv) {
  using namespace somaplan;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--version") {
      std::printf("somaplan-daemon %s\n", kVersionLine);
      return 0;
    }
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) env.emplace_back(*e);
  server::DaemonConfig config;
  try {
    config = server::load_config(argc, argv, env);
  } catch (const server::ConfigError& e) {
    std::fprintf(stderr, "somaplan-daemon: %s\n", e.what());
    return 2;
  }
  if (config.help) {
    std::fputs(server::config_usage().c_str(), stdout);
    return 0;
  }
  spdlog::set_level(spdlog::level::from_str(config.log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");

  // Block the signals in every thread; the signal_set below receives them.
  std::signal(SIGPIPE, SIG_IGN);
  std::unique_ptr<storage::Store> store;
  try {
    std::error_code ec;
    if (!config.data_dir.empty()) std::filesystem::create_directories(config.data_dir, ec);
    store = storage::Store::open(config.db);
  } catch (const std::exception& e) {
    spdlog::critical("cannot open the database {}: {}", config.db, e.what());
    return 1;
  }
  spdlog::info("database {} (schema version {})", config.db, store->schema_version());

  config.engine.worker_name = [] {
    char host[256] = "host";
    gethostname(host, sizeof host - 1);
    return std::string(host) + ":" + std::to_string(getpid());
  }();
  server::Engine engine(*store, config.engine);
  server::RequestHandler api(engine, config.api);
  server::HttpListener listener(api, config.listener);

  boost::asio::io_context signals_ctx;
  boost::asio::signal_set signals(signals_ctx, SIGTERM, SIGINT);
  int received = 0;
  signals.async_wait([&](const boost::system::error_code& ec, int sig) {
    if (!ec) received = sig;
  });

  engine.start();
  uint16_t port = 0;
  try {
    port = listener.start();
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    engine.drain(0);
    return 1;
  }
  spdlog::info("listening on http://{}:{} (dashboard from {})", config.listener.bind, port,
               config.api.dashboard_dir);
  if (!config.port_file.empty()) {
    const std::string tmp = config.port_file + ".tmp";
    std::ofstream(tmp) << port << "\n";
    std::filesystem::rename(tmp, config.port_file);  // readers never see a half-written file
  }

  signals_ctx.run();  // until SIGTERM or SIGINT
  spdlog::info("signal {}: draining (grace {} s)", received, config.grace_s);
  api.set_draining(true);
  engine.drain(config.grace_s);
  listener.stop();
  spdlog::info("stopped cleanly");
  return 0;
}
