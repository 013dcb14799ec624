// adept-sim: a simulated Adept controller terminal (VAL II monitor and editor) on a
// pseudo-terminal and/or a TCP port, with fault injection. docs/controller-link.md.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "adept_sim/endpoints.h"
#include "adept_sim/execute.h"
#include "adept_sim/monitor.h"
#include "adept_sim/run_command.h"
#include "adept_sim/session.h"
#include "adept_sim/store.h"
#include "link/module.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"
#include "somaplan/core/options.h"
#include "somaplan/plan/plan_json.h"
#include "somaplan/geometry/robot.h"
#include "somaplan/version.h"

namespace {

namespace sim = somaplan::adept_sim;

constexpr const char* kUsage =
    R"(usage: adept-sim [--pty] [--pty-link PATH] [--tcp-port N] [options]
       adept-sim run MODULE.v2 [...]   execute a module offline (adept-sim run --help)

A simulated Adept VAL II controller terminal: monitor prompt ". ", EDIT (editor prompt "  1? ",
E to leave), LISTP, DIRECTORY, DELETE, RENAME new = old, EXECUTE.

endpoints (at least one):
  --pty                 open a pseudo-terminal; prints "pty: /dev/pts/N" on stdout
  --pty-link PATH       also keep a symlink PATH to the current pty slave (implies --pty)
  --tcp-port N          listen on TCP port N (0: ephemeral); prints "tcp-port: N" on stdout
  --bind ADDR           address for --tcp-port (default 127.0.0.1)
programs and the work cell EXECUTE replays them in:
  --load FILE           load the programs of a .V2 module before serving
  --puzzle NAME         the parts on the bench (a shipped puzzle; default soma)
  --layout FILE         their presentations, JSON (default: RULES.md's default layout)
  --robot FILE          robot settings, JSON (default: RULES.md's defaults)
  --locations FILE      taught locations and tables (docs/val2.md, "The work cell")
faults (repeatable runs: --seed):
  --drop-rate R         probability that a typed character is lost (0..1)
  --corrupt-rate R      probability that a typed character arrives wrong (0..1)
  --seed N              seed of the fault generator (default 1)
  --delay-ms N          answer every line N ms late
  --disconnect-after-lines N   drop the link after answering N lines (a pty is then replaced)
  --refuse COMMAND      answer COMMAND (EDIT, LISTP, ...) with *Illegal monitor command*
  --lose-line N         the editor silently drops the N-th line of every edit (only LISTP
                        shows it)
  --faults-on WHERE     pty, tcp or both (default): the other endpoint stays clean, e.g. for
                        inspecting the program memory while the other one misbehaves
--help this text; --version the version.
)";

struct Options {
  bool pty = false;
  std::string pty_link;
  int tcp_port = -1;
  std::string bind = "127.0.0.1";
  std::vector<std::string> load;
  sim::Faults faults;
  std::set<std::string> refuse;
  int lose_line = 0;
  std::string faults_on = "both";  // pty, tcp or both
  std::string puzzle = "soma";
  std::string layout_file, robot_file, locations_file;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw somaplan::InputError("unreadable", path, "cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double parse_rate(const std::string& option, const std::string& v) {
  char* end = nullptr;
  double r = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !(r >= 0 && r <= 1))
    throw somaplan::InputError("bad_option", option, "'" + v + "' is not a probability in 0..1");
  return r;
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw somaplan::InputError("missing_value", a, "needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--version") {
      std::printf("%s %s\n", "adept-sim", somaplan::kVersionLine);
      std::exit(0);
    } else if (a == "--pty")
      o.pty = true;
    else if (a == "--pty-link") {
      o.pty_link = value();
      o.pty = true;
    } else if (a == "--tcp-port")
      o.tcp_port = static_cast<int>(somaplan::parse_integer_option(a, value(), 0, 65535));
    else if (a == "--bind")
      o.bind = value();
    else if (a == "--load")
      o.load.push_back(value());
    else if (a == "--puzzle")
      o.puzzle = value();
    else if (a == "--layout")
      o.layout_file = value();
    else if (a == "--robot")
      o.robot_file = value();
    else if (a == "--locations")
      o.locations_file = value();
    else if (a == "--lose-line")
      o.lose_line = static_cast<int>(somaplan::parse_integer_option(a, value(), 1, 1 << 30));
    else if (a == "--faults-on") {
      o.faults_on = value();
      if (o.faults_on != "pty" && o.faults_on != "tcp" && o.faults_on != "both")
        throw somaplan::InputError("bad_option", a,
                                   "'" + o.faults_on + "' is not pty, tcp or both");
    } else if (a == "--drop-rate")
      o.faults.drop_rate = parse_rate(a, value());
    else if (a == "--corrupt-rate")
      o.faults.corrupt_rate = parse_rate(a, value());
    else if (a == "--seed")
      o.faults.seed =
          static_cast<uint64_t>(somaplan::parse_integer_option(a, value(), 0, 1L << 40));
    else if (a == "--delay-ms")
      o.faults.delay_ms = static_cast<int>(somaplan::parse_integer_option(a, value(), 0, 600000));
    else if (a == "--disconnect-after-lines")
      o.faults.disconnect_after_lines =
          static_cast<int>(somaplan::parse_integer_option(a, value(), 1, 1 << 30));
    else if (a == "--refuse") {
      std::string c = value();
      for (char& ch : c) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      o.refuse.insert(c);
    } else
      throw somaplan::InputError("bad_option", a, "unknown option (see --help)");
  }
  if (!o.pty && o.tcp_port < 0)
    throw somaplan::InputError("missing_endpoint", "", "give --pty, --pty-link or --tcp-port");
  return o;
}

void say(const std::string& line) {
  std::fputs((line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "run") return sim::run_command(argc - 1, argv + 1);
  Options options;
  try {
    options = parse_options(argc, argv);
  } catch (const somaplan::InputError& e) {
    std::fprintf(stderr, "adept-sim: %s\n", e.what());
    return 2;
  }
  sim::ProgramStore store;
  for (const std::string& file : options.load) {
    std::ifstream in(file);
    if (!in) {
      std::fprintf(stderr, "adept-sim: cannot read %s\n", file.c_str());
      return 2;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    try {
      for (const auto& p : somaplan::link::parse_module(ss.str()))
        store.put({p.name, p.params, p.body});
    } catch (const somaplan::InputError& e) {
      std::fprintf(stderr, "adept-sim: %s: %s\n", file.c_str(), e.what());
      return 2;
    }
  }
  sim::MonitorOptions monitor_options;
  monitor_options.refuse = options.refuse;
  monitor_options.lose_line = options.lose_line;
  sim::WorkCell cell;
  try {
    const somaplan::Puzzle* puzzle = somaplan::find_puzzle(options.puzzle);
    if (!puzzle)
      throw somaplan::InputError("unknown_puzzle", "--puzzle",
                                 "no shipped puzzle named '" + options.puzzle + "'");
    cell.parts = puzzle->parts;
    cell.layout =
        options.layout_file.empty()
            ? somaplan::default_layout(cell.parts)
            : somaplan::layout_from_json(nlohmann::json::parse(read_text(options.layout_file)));
    somaplan::validate_layout(cell.layout, cell.parts);
    if (!options.robot_file.empty())
      cell.robot = somaplan::robot_from_json(nlohmann::json::parse(read_text(options.robot_file)));
    if (!options.locations_file.empty()) {
      cell.locations_text = read_text(options.locations_file);
      cell.locations_file = options.locations_file;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adept-sim: %s\n", e.what());
    return 2;
  }
  if (sim::can_execute())
    monitor_options.execute = [cell](const sim::ProgramStore& s, const std::string& name) {
      return sim::execute_stored(s, name, cell);
    };

  // Signals are taken by sigwait below; a peer that goes away must not kill us.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ::signal(SIGPIPE, SIG_IGN);

  // --refuse is a fault too: it applies where the faults do.
  sim::MonitorOptions clean = monitor_options;
  clean.refuse.clear();
  clean.lose_line = 0;
  const sim::MonitorOptions tcp_options = options.faults_on == "pty" ? clean : monitor_options;
  const sim::MonitorOptions pty_options = options.faults_on == "tcp" ? clean : monitor_options;
  const sim::Faults tcp_faults = options.faults_on == "pty" ? sim::Faults{} : options.faults;
  const sim::Faults pty_faults = options.faults_on == "tcp" ? sim::Faults{} : options.faults;
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  try {
    if (options.tcp_port >= 0) {
      int bound = 0;
      int listener = sim::listen_tcp(options.bind, options.tcp_port, bound);
      say("tcp-port: " + std::to_string(bound));
      threads.emplace_back(
          [&, listener] { sim::serve_tcp(listener, store, tcp_options, tcp_faults, stop); });
    }
    if (options.pty) {
      // The first pty is opened here so that an error is reported before serving.
      sim::Pty probe = sim::open_pty();
      sim::close_pty(probe);
      threads.emplace_back([&] {
        try {
          sim::serve_pty(
              store, pty_options, pty_faults, options.pty_link,
              [](const std::string& path) { say("pty: " + path); }, stop);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "adept-sim: pty: %s\n", e.what());
          std::_Exit(1);
        }
      });
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adept-sim: %s\n", e.what());
    return 1;
  }
  int sig = 0;
  sigwait(&signals, &sig);
  stop = true;
  for (std::thread& t : threads) t.join();
  if (!options.pty_link.empty()) ::unlink(options.pty_link.c_str());
  // Connection threads are detached and may still be finishing a line: leave without unwinding.
  std::fflush(stdout);
  std::_Exit(0);
}
