// The whole chain with real processes and links: somaplan plans a figure and emits its VAL II
// module, somaplan-client streams it to adept-sim over a pty or TCP and EXECUTEs it, and the
// simulator's replay builds exactly the figure. Then each injected fault, end to end: the
// client's message, and the simulator's DIRECTORY (read over its clean endpoint) shows no
// program under the real name.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>

#include "link/loader.h"
#include "link/module.h"
#include "link/tcp.h"
#include "link/terminal.h"
#include "process.h"
#include "somaplan/geometry/geometry.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"

namespace {

namespace lk = somaplan::link;
using somaplan::testing::bin;
using somaplan::testing::Child;
using somaplan::testing::Result;
using somaplan::testing::run;
using namespace std::chrono_literals;

std::string scratch_dir() {
  static std::string dir = [] {
    std::string d = ::testing::TempDir() + "/clients_e2e_" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::string scratch(const std::string& name) {
  return scratch_dir() + "/" + name;
}

// The cube's plan and its VAL II module, made once by the planner's own CLI.
const std::string& cube_module_path() {
  static std::once_flag once;
  static std::string path;
  std::call_once(once, [] {
    const std::string plan = scratch("cube.plan.json");
    // The best plan, not --first: the first plan found puts its last part down displaced where
    // it is not stable, and EXECUTE, which now runs the program as motion, sees it fall (an open
    // finding of issue 11 for the planner).
    Result p = run({bin("somaplan"), "plan", "--shape", "cube", "--json"}, scratch("plan"), 60s);
    ASSERT_EQ(p.status, 0) << p.err;
    std::ofstream(plan) << p.out;
    path = scratch("cube.v2");
    Result v = run({bin("somaplan"), "val2", plan, "-o", path}, scratch("val2"));
    ASSERT_EQ(v.status, 0) << v.err;
  });
  return path;
}

struct Sim {
  std::unique_ptr<Child> child;
  std::string pty_link;
  int tcp_port = 0;
};

Sim start_sim(const std::string& name, std::vector<std::string> extra) {
  Sim s;
  s.pty_link = scratch(name + ".tty");
  std::vector<std::string> argv = {bin("adept-sim"), "--pty-link", s.pty_link, "--tcp-port", "0"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  s.child = std::make_unique<Child>(argv, scratch(name + ".sim"), true);
  std::string port = s.child->line_starting("tcp-port: ", 5s);
  EXPECT_FALSE(port.empty()) << somaplan::testing::slurp(scratch(name + ".sim.err"));
  s.tcp_port = port.empty() ? 0 : std::stoi(port);
  EXPECT_FALSE(s.child->line_starting("pty: ", 5s).empty());
  return s;
}

// DIRECTORY over the simulator's TCP endpoint, as the test's own operator would read it.
std::vector<std::string> directory_of(const Sim& s) {
  lk::Timeouts t;
  t.prompt = 2000ms;
  t.quiet = 50ms;
  lk::Terminal term(lk::connect_tcp({"127.0.0.1", s.tcp_port}), t);
  term.attach();
  return lk::directory(term);
}

std::vector<std::string> module_programs() {
  std::vector<std::string> names;
  for (const auto& p : lk::parse_module(somaplan::testing::slurp(cube_module_path()))) {
    std::string n = p.name;
    for (char& c : n) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The shape EXECUTE printed: "z = k" then that layer's rows, up to "Program completed".
somaplan::Cells assembled_from(const std::string& out) {
  std::istringstream in(out);
  std::string line, text;
  bool in_shape = false;
  while (std::getline(in, line)) {
    if (line.rfind("Assembled:", 0) == 0) {
      in_shape = true;
      continue;
    }
    if (!in_shape) continue;
    if (line == "Program completed") break;
    if (line.rfind("z = ", 0) == 0) {
      if (!text.empty()) text += "\n";
      continue;
    }
    text += line + "\n";
  }
  if (text.empty()) return {};
  return somaplan::normalize(somaplan::parse_shape_text(text).cells);
}

somaplan::Cells cube() {
  return somaplan::normalize(somaplan::find_figure("cube")->shape.cells);
}

std::vector<std::string> client(std::vector<std::string> extra) {
  std::vector<std::string> argv = {bin("somaplan-client"), "--file", cube_module_path()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

TEST(EndToEnd, ModuleOverPtyExecutesToTheFigure) {
  Sim s = start_sim("pty_ok", {});
  Result r = run(client({"--device", s.pty_link, "--baud", "9600", "--execute"}), scratch("c1"));
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("Program completed"), std::string::npos) << r.out;
  EXPECT_EQ(assembled_from(r.out), cube()) << r.out;
  // EXECUTE ran the program itself as motion on the simulated work cell (issue 11).
  EXPECT_NE(r.out.find(" motions)"), std::string::npos) << r.out;
  EXPECT_EQ(directory_of(s), module_programs());
  // Not a terminal: plain progress lines, no bar.
  EXPECT_NE(r.err.find("somaplan-client: loading plan: "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
}

TEST(EndToEnd, ModuleOverTcpExecutesToTheFigureAndReloadReplaces) {
  Sim s = start_sim("tcp_ok", {});
  const std::string where = "127.0.0.1:" + std::to_string(s.tcp_port);
  Result r = run(client({"--tcp", where, "--execute"}), scratch("c2"));
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_EQ(assembled_from(r.out), cube()) << r.out;
  EXPECT_NE(r.out.find(" motions)"), std::string::npos) << r.out;
  // A second load replaces every program in place.
  Result again = run(client({"--tcp", where}), scratch("c2b"));
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("replaced plan"), std::string::npos) << again.err;
  EXPECT_EQ(directory_of(s), module_programs());
}

TEST(EndToEnd, ExecuteReportsTheFirstBrokenRule) {
  // The plan program with its first part's block moved to the end: still VAL II the parser
  // reads, but a different order of assembly, which the checker's world must refuse.
  std::vector<lk::Program> programs =
      lk::parse_module(somaplan::testing::slurp(cube_module_path()));
  std::vector<std::string>& body = programs.front().body;
  auto is_block = [](const std::string& l) {
    return l.find("----- The placing of") != std::string::npos;
  };
  std::vector<size_t> starts;
  for (size_t i = 0; i < body.size(); ++i)
    if (is_block(body[i])) starts.push_back(i);
  ASSERT_GE(starts.size(), 7u) << "the emitter's step comments changed";
  std::vector<std::string> first(body.begin() + starts[0], body.begin() + starts[1]);
  body.erase(body.begin() + starts[0], body.begin() + starts[1]);
  auto pat = std::find_if(body.begin(), body.end(), [](const std::string& l) {
    return l.find("zvpaticube") != std::string::npos;
  });
  ASSERT_NE(pat, body.end());
  body.insert(pat, first.begin(), first.end());
  const std::string bad = scratch("reordered.v2");
  std::ofstream(bad) << lk::module_text(programs);

  Sim s = start_sim("broken", {});
  Result r = run({bin("somaplan-client"), "--file", bad, "--tcp",
                  "127.0.0.1:" + std::to_string(s.tcp_port), "--execute"},
                 scratch("c3"));
  EXPECT_EQ(r.status, 1) << r.err << r.out;
  EXPECT_NE(r.err.find("somaplan-client: EXECUTE plan failed: *"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("Program completed"), std::string::npos) << r.out;
}

// ---- faults, end to end ----------------------------------------------------------------------

struct FaultCase {
  const char* name;
  std::vector<std::string> sim_options;
  std::vector<std::string> client_options;
  const char* message;  // in the client's stderr
};

class Faults : public ::testing::TestWithParam<FaultCase> {};

TEST_P(Faults, ClientReportsAndNoPartialProgramUnderTheRealName) {
  const FaultCase& f = GetParam();
  std::vector<std::string> sim_options = {"--faults-on", "pty"};
  sim_options.insert(sim_options.end(), f.sim_options.begin(), f.sim_options.end());
  Sim s = start_sim(std::string("fault_") + f.name, sim_options);
  std::vector<std::string> options = {"--device", s.pty_link, "--timeout-ms", "400"};
  options.insert(options.end(), f.client_options.begin(), f.client_options.end());
  Result r = run(client(options), scratch(std::string("cf_") + f.name), 40s);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find(f.message), std::string::npos) << r.err;
  std::vector<std::string> dir = directory_of(s);
  EXPECT_EQ(std::count(dir.begin(), dir.end(), "PLAN"), 0) << ::testing::PrintToString(dir);
}

INSTANTIATE_TEST_SUITE_P(
    EndToEnd, Faults,
    ::testing::Values(
        FaultCase{"drop",
                  {"--drop-rate", "0.05", "--seed", "5"},
                  {"--retries", "1"},
                  "transfer failed (garbled echo): garbled echo from "},
        FaultCase{"corrupt",
                  {"--corrupt-rate", "0.05", "--seed", "9"},
                  {"--retries", "0"},
                  "controller echoed '"},
        FaultCase{"delay",
                  {"--delay-ms", "700"},
                  {"--retries", "0"},
                  "transfer failed (timeout): no prompt after pressing return from "},
        FaultCase{"disconnect",
                  {"--disconnect-after-lines", "12"},
                  {"--retries", "1"},
                  "transfer failed (connection lost): connection to "},
        FaultCase{"lose_line",
                  {"--lose-line", "5"},
                  {"--retries", "1"},
                  "transfer failed (verification failed): LISTP t_plan differs at line 6: "},
        FaultCase{"refuse_edit",
                  {"--refuse", "EDIT"},
                  {},
                  "transfer failed (controller error): controller answered 'EDIT t_plan' with "
                  "*Illegal monitor command*"}),
    [](const ::testing::TestParamInfo<FaultCase>& i) { return std::string(i.param.name); });

// On a terminal the client draws a bar (carriage returns, '#'), not a line per quarter.
TEST(EndToEnd, ProgressIsABarOnATerminal) {
  Sim s = start_sim("bar", {});
  int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  int slave = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  somaplan::testing::SpawnOptions to_pty;
  to_pty.stderr_fd = slave;  // the client draws its progress bar only on a terminal
  Child c(client({"--tcp", "127.0.0.1:" + std::to_string(s.tcp_port)}), scratch("progress"),
          to_pty);
  ::close(slave);
  std::string seen;
  char buf[4096];
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  for (;;) {
    pollfd p{master, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      ssize_t n = ::read(master, buf, sizeof buf);
      if (n > 0) seen.append(buf, static_cast<size_t>(n));
    }
    if (!c.running()) break;
    if (std::chrono::steady_clock::now() > deadline) {
      c.kill_hard();
      break;
    }
  }
  const int status = c.exit_status_or(-1);
  for (;;) {  // what is still buffered
    pollfd p{master, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) break;
    ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;
    seen.append(buf, static_cast<size_t>(n));
  }
  ::close(master);
  EXPECT_EQ(status, 0) << seen;
  EXPECT_NE(seen.find("\rplan         [#"), std::string::npos) << seen;
  int lines = 0;
  for (const auto& p : lk::parse_module(somaplan::testing::slurp(cube_module_path())))
    lines += static_cast<int>(p.body.size());
  const std::string done = std::to_string(lines) + "/" + std::to_string(lines) + " lines";
  EXPECT_NE(seen.find("] " + done), std::string::npos) << seen;
  EXPECT_EQ(seen.find("loading plan:"), std::string::npos) << seen;
}

TEST(EndToEnd, BadUsageIsExplained) {
  Result r =
      run({bin("somaplan-client"), "--file", "x.v2", "--device", "/dev/null", "--parity", "mark"},
          scratch("c4"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--parity: 'mark' is not a parity (expected none, even or odd)"),
            std::string::npos)
      << r.err;
  Result nodev = run(client({"--device", scratch("no-such-tty")}), scratch("c5"));
  EXPECT_EQ(nodev.status, 1);
  EXPECT_NE(nodev.err.find("cannot open " + scratch("no-such-tty")), std::string::npos)
      << nodev.err;
}

}  // namespace
