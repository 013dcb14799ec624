// Issue 12 item 11: a shape's plans span every cell it was planned for, so somaplan-client
// --shape must be told which cell it loads for and must get that cell's program. Real
// somaplan-daemon, real somaplan-client processes, real HTTP on loopback.
//
// The cube is planned three times: for a 25.4 mm cubit (RULES.md's default), for a 30 mm cubit,
// and for 30 mm with two presentations' locations swapped (another layout, same robot). Before
// this item the client took the shape's first listed plan whatever the cell: a 30 mm cell was
// sent the 25.4 mm program.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "client/http.h"
#include "process.h"
#include "somaplan/geometry/parts.h"
#include "somaplan/geometry/robot.h"
#include "somaplan/plan/plan_json.h"

namespace {

using nlohmann::json;
using somaplan::testing::bin;
using somaplan::testing::Child;
using somaplan::testing::Result;
using somaplan::testing::run;
using somaplan::testing::slurp;
using namespace std::chrono_literals;
namespace cl = somaplan::client;

// One daemon and the three plans for the whole suite (planning is the slow part); the tests
// only read.
class ShapeCell : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
#if SOMAPLAN_HAVE_DAEMON
    dir_ = ::testing::TempDir() + "/shape_cell_" + std::to_string(::getpid());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    const std::string port_file = dir_ + "/port";
    daemon_ = new Child({bin("somaplan-daemon"), "--port", "0", "--port-file", port_file,
                         "--data-dir", dir_ + "/data", "--workers", "2"},
                        dir_ + "/daemon", false);
    for (int i = 0; i < 500 && slurp(port_file).empty(); ++i) std::this_thread::sleep_for(10ms);
    std::string port = slurp(port_file);
    while (!port.empty() && std::isspace(static_cast<unsigned char>(port.back()))) port.pop_back();
    if (port.empty()) return;  // SetUp reports it
    server_ = "http://127.0.0.1:" + port;
    plan_three();
#endif
  }
  static void TearDownTestSuite() {
    delete daemon_;
    daemon_ = nullptr;
  }
  void SetUp() override {
#if !SOMAPLAN_HAVE_DAEMON
    GTEST_SKIP() << "this build has no somaplan-daemon target";
#endif
    ASSERT_FALSE(server_.empty()) << slurp(dir_ + "/daemon.err");
    ASSERT_EQ(hash_.size(), 64u) << "the three jobs were not planned: " << cubit_25_.dump()
                                 << cubit_30_.dump() << cubit_30_swapped_.dump();
  }

  static cl::HttpResponse get(const std::string& target) {
    return cl::http_request(cl::parse_server_url(server_), "GET", target, "");
  }

  static std::string submit(const json& request) {
    cl::HttpResponse r = cl::http_request(cl::parse_server_url(server_), "POST", "/v1/jobs", "",
                                          request.dump(), "application/json");
    return json::parse(r.body, nullptr, false).value("id", "");
  }

  // Waits for the job to end; returns its view.
  static json finished(const std::string& id) {
    for (int i = 0; !id.empty() && i < 1200; ++i) {
      json j = json::parse(get("/v1/jobs/" + id).body);
      if (j["state"] != "queued" && j["state"] != "running") return j;
      std::this_thread::sleep_for(50ms);
    }
    return {{"state", "not finished"}, {"id", id}};
  }

  // The 25.4 mm plan is stored first (the one the old client took); the two 30 mm jobs are
  // planned by the two workers side by side.
  static void plan_three() {
    json layout = somaplan::layout_to_json(somaplan::default_layout(somaplan::soma_parts()));
    std::swap(layout[0]["location"], layout[1]["location"]);
    cubit_25_ = finished(submit({{"figure", "cube"}}));
    const std::string a = submit({{"figure", "cube"}, {"robot", {{"cubit_mm", 30}}}});
    const std::string b =
        submit({{"figure", "cube"}, {"robot", {{"cubit_mm", 30}}}, {"layout", layout}});
    cubit_30_ = finished(a);
    cubit_30_swapped_ = finished(b);
    for (const json* j : {&cubit_25_, &cubit_30_, &cubit_30_swapped_})
      if ((*j)["state"] != "succeeded") return;  // SetUp reports it
    if (cubit_25_["shape_hash"] != cubit_30_["shape_hash"] ||
        cubit_25_["shape_hash"] != cubit_30_swapped_["shape_hash"])
      return;
    hash_ = cubit_25_["shape_hash"];
  }

  // The module the daemon serves for a plan id.
  std::string module_of(const std::string& plan_id) {
    cl::HttpResponse r = get("/v1/plans/" + plan_id + "/val2?format=module");
    EXPECT_EQ(r.status, 200) << r.body;
    return r.body;
  }

  Result client(std::vector<std::string> args, const std::string& name) {
    args.insert(args.begin(), {bin("somaplan-client"), "--server", server_});
    return run(args, dir_ + "/" + name, 30s);
  }

  std::string settings_hash_of(const json& job) {
    const json list = json::parse(get("/v1/shapes/" + hash_ + "/plans?limit=500").body);
    for (const json& p : list["plans"])
      if (p["job_id"] == job["id"]) return p["planned_for"].value("settings_hash", "");
    return "";
  }

  static inline std::string dir_, server_, hash_;
  static inline Child* daemon_ = nullptr;
  static inline json cubit_25_, cubit_30_, cubit_30_swapped_;
};

// The failure as the issue found it: --shape alone took the first plan listed (the 25.4 mm
// one, planned first), whatever cell the lab runs. Now the cell is required.
TEST_F(ShapeCell, ShapeWithoutTheCellIsRefused) {
  const std::string out = dir_ + "/any.v2";
  Result r = client({"--shape", hash_, "--out", out}, "no_cell");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("--shape needs the settings of the cell"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--cubit-mm"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "a program was saved for no stated cell";
}

TEST_F(ShapeCell, CubitChoosesThatCubitsProgram) {
  const std::string out = dir_ + "/c25.v2";
  Result r = client({"--shape", hash_, "--cubit-mm", "25.4", "--out", out}, "c25");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(out), module_of(cubit_25_["plans"][0]));
  EXPECT_NE(slurp(out), module_of(cubit_30_["plans"][0]));
}

// Two layouts planned for a 30 mm cubit: --cubit-mm 30 (or a robot file saying 30 mm) cannot
// tell them apart, so the client refuses and names both settings hashes; a settings hash
// takes exactly its plan.
TEST_F(ShapeCell, AmbiguousCellIsRefusedNamingTheChoices) {
  const std::string a = settings_hash_of(cubit_30_), b = settings_hash_of(cubit_30_swapped_);
  ASSERT_EQ(a.size(), 64u);
  ASSERT_EQ(b.size(), 64u);
  ASSERT_NE(a, b);
  const std::string robot = dir_ + "/robot.json";
  std::ofstream(robot) << json{{"cubit_mm", 30}}.dump();
  for (const auto& args :
       {std::vector<std::string>{"--cubit-mm", "30"}, std::vector<std::string>{"--robot", robot}}) {
    std::vector<std::string> all = {"--shape", hash_, "--out", dir_ + "/amb.v2"};
    all.insert(all.end(), args.begin(), args.end());
    Result r = client(all, "ambiguous");
    EXPECT_EQ(r.status, 3) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("ambiguous"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--settings-hash " + a), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--settings-hash " + b), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(settings_hash_of(cubit_25_)), std::string::npos)
        << "the 25.4 mm settings do not match and are not a choice: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ + "/amb.v2"));
  }
  const std::string out = dir_ + "/swapped.v2";
  Result r = client({"--shape", hash_, "--settings-hash", b, "--out", out}, "by_hash");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(out), module_of(cubit_30_swapped_["plans"][0]));
}

TEST_F(ShapeCell, CellNoPlanWasMadeForIsRefusedListingWhatThereIs) {
  Result r = client({"--shape", hash_, "--cubit-mm", "40", "--out", dir_ + "/c40.v2"}, "c40");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("no plan of shape " + hash_ + " for cubit 40 mm"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--settings-hash " + settings_hash_of(cubit_25_)), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("cubit 30 mm"), std::string::npos) << r.err;
}

// By plan or job the cell, when given, is checked against the plan itself.
TEST_F(ShapeCell, PlanForAnotherCellIsRefusedByPlanAndByJob) {
  const std::string p25 = cubit_25_["plans"][0];
  Result by_plan = client({"--plan", p25, "--cubit-mm", "30", "--out", dir_ + "/p.v2"}, "plan");
  EXPECT_EQ(by_plan.status, 3) << by_plan.err;
  EXPECT_NE(by_plan.err.find("plan " + p25 + " was planned for cubit 25.4 mm"), std::string::npos)
      << by_plan.err;
  Result by_job = client(
      {"--job", cubit_30_["id"].get<std::string>(), "--cubit-mm", "30", "--out", dir_ + "/j.v2"},
      "job");
  ASSERT_EQ(by_job.status, 0) << by_job.err;
  EXPECT_EQ(slurp(dir_ + "/j.v2"), module_of(cubit_30_["plans"][0]));
}

TEST_F(ShapeCell, BadCellOptionsAreUsageErrors) {
  const std::string bad_robot = dir_ + "/bad_robot.json";
  std::ofstream(bad_robot) << R"({"cubit_mm": 30, "cubit": 1})";
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--cubit-mm", "-3"}, "not a positive number of millimetres"},
      {{"--cubit-mm", "30mm"}, "not a positive number of millimetres"},
      {{"--settings-hash", "abc"}, "not a settings hash"},
      {{"--robot", dir_ + "/missing.json"}, "cannot read the file"},
      {{"--robot", bad_robot}, "cubit"},
  };
  for (const auto& [args, words] : cases) {
    std::vector<std::string> all = {"--shape", std::string(64, 'a')};
    all.insert(all.end(), args.begin(), args.end());
    Result r = client(all, "bad");
    EXPECT_EQ(r.status, 2) << args[0] << " " << args[1] << ": " << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  }
}

}  // namespace
