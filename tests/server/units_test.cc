// Pieces of the daemon without sockets: hashing, shape keys, request parsing, settings,
// static file paths, moving plans on the table.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "somaplan/api/job_request.h"
#include "somaplan/api/job_spec.h"
#include "somaplan/api/sha256.h"
#include "somaplan/api/static_files.h"
#include "somaplan/api/views.h"
#include "somaplan/assemble/plan_transform.h"
#include "somaplan/check/check.h"
#include "somaplan/core/errors.h"
#include "somaplan/server/config.h"
#include "support.h"

namespace somaplan::test {
namespace {

TEST(Sha256, KnownVectors) {
  using api::sha256_hex;
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

Cells cells_of(const json& j) {
  Cells out;
  for (const auto& c : j) out.push_back({c[0].get<int>(), c[1].get<int>(), c[2].get<int>()});
  return sorted(out);
}

// An L-tromino-plus shape with no vertical symmetry.
json ell_shape() {
  return json::array({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, 1}});
}

TEST(ShapeHash, SameAnywhereOnTheTableAndTurnedAboutTheVertical) {
  const std::string h = api::shape_hash(cells_of(ell_shape()));
  EXPECT_EQ(h.size(), 64u);
  for (int q = 0; q < 4; ++q)
    EXPECT_EQ(api::shape_hash(cells_of(turned_cells(ell_shape(), q, 7 - q, -3 * q))), h) << q;
  // Its mirror image is another shape (no vertical turn maps one onto the other).
  json mirror = json::array();
  for (const auto& c : ell_shape()) mirror.push_back({-c[0].get<int>(), c[1], c[2]});
  EXPECT_NE(api::shape_hash(cells_of(mirror)), h);
  // Lying on its side is another shape too: gravity tells.
  json side = json::array();
  for (const auto& c : ell_shape()) side.push_back({c[2], c[1], c[0]});
  EXPECT_NE(api::shape_hash(cells_of(side)), h);
}

TEST(TableMove, FindsTheTurnAndOffset) {
  const Cells a = cells_of(ell_shape());
  for (int q = 0; q < 4; ++q) {
    const Cells b = cells_of(turned_cells(ell_shape(), q, 5, -2));
    auto m = find_table_move(a, b);
    ASSERT_TRUE(m) << q;
    EXPECT_EQ(move_cells(a, *m), b);
    EXPECT_EQ(m->quarter_turns, q);
  }
  EXPECT_FALSE(find_table_move(a, cells_of(cube_cells())));
  EXPECT_EQ(centre_cell(cells_of(cube_cells(-4, 2))), (Cell{-3, 3, 0}));
}

std::string cube_request(int dx = 0, int dy = 0) {
  return json{{"shape", {{"cells", cube_cells(dx, dy)}}}}.dump();
}

TEST(JobRequest, KeysSeparateIdenticalMovedAndDifferentRequests) {
  const auto a = api::job_keys(api::parse_job_request(cube_request()));
  const auto b = api::job_keys(api::parse_job_request(cube_request(4, -1)));
  const auto figure = api::job_keys(api::parse_job_request(R"({"figure": "cube"})"));
  EXPECT_EQ(a.shape_hash, b.shape_hash);
  EXPECT_EQ(a.input_key, b.input_key);
  EXPECT_NE(a.exact_key, b.exact_key);
  EXPECT_EQ(figure.exact_key, a.exact_key);  // the library's cube is the same request
  auto k = api::parse_job_request(
      json{{"shape", {{"cells", cube_cells()}}}, {"options", {{"best_k", 2}}}}.dump());
  EXPECT_EQ(k.options.best_k, 2);
  EXPECT_NE(api::job_keys(k).input_key, a.input_key);
  // The stored form reads back to the same keys.
  const auto spec = api::parse_job_request(cube_request(1, 1));
  const auto back = api::spec_from_json(api::spec_to_json(spec));
  EXPECT_EQ(api::job_keys(back).exact_key, api::job_keys(spec).exact_key);
}

void expect_input_error(const std::string& body, const std::string& code,
                        const std::string& where_prefix) {
  try {
    api::parse_job_request(body);
    ADD_FAILURE() << "accepted: " << body.substr(0, 80);
  } catch (const InputError& e) {
    if (!code.empty()) {
      EXPECT_EQ(e.code(), code) << e.what();
    }
    EXPECT_EQ(e.where().rfind(where_prefix, 0), 0u) << e.where() << " / " << e.what();
  }
}

TEST(JobRequest, ErrorsNameTheFieldAndThePlannersCode) {
  expect_input_error("{}", "missing_shape", "");
  expect_input_error(R"({"figure": "cube", "shape_text": "#"})", "ambiguous_shape", "");
  expect_input_error(R"({"figure": "no_such_thing"})", "unknown_figure", "figure");
  expect_input_error(R"({"figure": "cube", "colour": 1})", "unknown_key", "colour");
  expect_input_error(R"({"figure": "cube", "options": {"best_k": 0}})", "out_of_range",
                     "options.best_k");
  expect_input_error(R"({"figure": "cube", "options": {"best_k": 99999999999999999999}})", "",
                     "options.best_k");
  expect_input_error(R"({"figure": "cube", "options": {"deadline_s": -1}})", "out_of_range",
                     "options.deadline_s");
  expect_input_error(R"({"shape": {"cells": [[0,0,0],[1,0,"x"]]}})", "", "shape.cells[1]");
  expect_input_error(R"({"shape": {"cells": [[0,0,0],[1e400,0,0]]}})", "", "");
  expect_input_error(R"({"shape": {"cells": [[0,0,0],[99999999,0,0]]}})", "", "shape.cells[1]");
  expect_input_error(R"({"shape": {"cells": [[0,0,0],[1,0,0]]}})", "", "");  // volume
  expect_input_error(R"({"shape_text": "##\n#?\n"})", "", "shape_text");
  expect_input_error(R"({"figure": "cube", "robot": {"cubit_mm": -1}})", "", "robot.cubit_mm");
  expect_input_error(R"({"figure": "cube", "parts": "no_such_puzzle"})", "", "parts");
  expect_input_error(R"({"figure": "cube")", "", "line 1");
  expect_input_error(std::string(10000, '[') + std::string(10000, ']'), "too_deep", "line 1");
  expect_input_error("[1, 2]", "wrong_type", "");
}

TEST(Config, FlagsBeatEnvironmentBeatFile) {
  TempDir dir;
  std::ofstream(dir.file("c.json")) << R"({"port": 9001, "workers": 3, "token": "file"})";
  const std::string file = dir.file("c.json");
  const char* argv[] = {"somaplan-daemon", "--config", file.c_str(),
                        "--workers",       "5",        "--auth-reads"};
  auto c = server::load_config(
      6, argv, {"SOMAPLAN_WORKERS=4", "SOMAPLAN_TOKEN=env", "SOMAPLAN_DATA_DIR=/tmp/x"});
  EXPECT_EQ(c.listener.port, 9001);
  EXPECT_EQ(c.engine.workers, 5);
  EXPECT_EQ(c.api.token, "env");
  EXPECT_TRUE(c.api.auth_reads);
  EXPECT_EQ(c.db, "/tmp/x/somaplan.db");
  EXPECT_EQ(c.listener.bind, "127.0.0.1");
  const char* bad[] = {"somaplan-daemon", "--workers", "many"};
  EXPECT_THROW(server::load_config(3, bad, {}), server::ConfigError);
  const char* unknown[] = {"somaplan-daemon", "--colour", "red"};
  EXPECT_THROW(server::load_config(3, unknown, {}), server::ConfigError);
  const char* defaults[] = {"somaplan-daemon"};
  auto d = server::load_config(1, defaults, {});
  EXPECT_EQ(d.listener.port, server::kDefaultPort);
  EXPECT_EQ(d.data_dir, "./data");
}

TEST(StaticFiles, ServesInsideTheDirectoryOnly) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("www/assets"));
  std::ofstream(dir.file("www/index.html")) << "<html>dash</html>";
  std::ofstream(dir.file("www/assets/app.js")) << "let x = 1;";
  std::ofstream(dir.file("secret.txt")) << "secret";
  const std::string www = dir.file("www");
  auto index = api::serve_static(www, "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.body, "<html>dash</html>");
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  auto js = api::serve_static(www, "/assets/app.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  for (const char* p :
       {"/../secret.txt", "/assets/../../secret.txt", "/%2e%2e/secret.txt", "/..%2fsecret.txt",
        "/assets%2f..%2f..%2fsecret.txt", "/%00", "/assets/..\\..\\secret.txt", "/nope.js", "/%zz"})
    EXPECT_EQ(api::serve_static(www, p).status, 404) << p;
  auto none = api::serve_static(dir.file("absent"), "/");
  EXPECT_EQ(none.status, 200);
  EXPECT_NE(none.body.find("dashboard is not installed"), std::string::npos);
  EXPECT_EQ(api::content_type_for("a.svg"), "image/svg+xml");
  EXPECT_EQ(api::content_type_for("a.CSS"), "text/css; charset=utf-8");
}

// Issue 15: the precompressed copies the build writes, sent when the client accepts them, and
// the cache lifetimes by kind of file.
std::string header_of(const api::Response& r, const std::string& name) {
  for (const auto& [k, v] : r.headers)
    if (k == name) return v;
  return "";
}

TEST(StaticFiles, SendsThePrecompressedCopyTheClientAccepts) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("www/assets"));
  std::ofstream(dir.file("www/index.html")) << "<html>dash</html>";
  std::ofstream(dir.file("www/assets/app-1a2b3c4d.js")) << "plain";
  std::ofstream(dir.file("www/assets/app-1a2b3c4d.js.gz")) << "gzipped";
  std::ofstream(dir.file("www/assets/app-1a2b3c4d.js.br")) << "brotli";
  std::ofstream(dir.file("www/figures.json")) << "{}";
  const std::string www = dir.file("www");
  const char* js = "/assets/app-1a2b3c4d.js";
  auto plain = api::serve_static(www, js);
  EXPECT_EQ(plain.body, "plain");
  EXPECT_EQ(header_of(plain, "Content-Encoding"), "");
  EXPECT_EQ(header_of(plain, "Vary"), "Accept-Encoding");
  EXPECT_EQ(header_of(plain, "Cache-Control"), "public, max-age=31536000, immutable");
  auto gz = api::serve_static(www, js, "gzip, deflate");
  EXPECT_EQ(gz.body, "gzipped");
  EXPECT_EQ(header_of(gz, "Content-Encoding"), "gzip");
  EXPECT_EQ(gz.content_type, "text/javascript; charset=utf-8");  // the asset's type, not .gz's
  auto br = api::serve_static(www, js, "gzip, deflate, br");
  EXPECT_EQ(br.body, "brotli");
  EXPECT_EQ(header_of(br, "Content-Encoding"), "br");
  EXPECT_EQ(api::serve_static(www, js, "br;q=0, gzip").body, "gzipped");
  EXPECT_EQ(api::serve_static(www, js, "gzip;q=0").body, "plain");
  EXPECT_EQ(api::serve_static(www, js, "*").body, "brotli");
  auto index = api::serve_static(www, "/", "gzip");
  EXPECT_EQ(index.body, "<html>dash</html>");  // no copy: sent as is, no Vary
  EXPECT_EQ(header_of(index, "Vary"), "");
  EXPECT_EQ(header_of(index, "Cache-Control"), "no-cache");
  EXPECT_EQ(header_of(api::serve_static(www, "/figures.json"), "Cache-Control"),
            "public, max-age=3600");
  EXPECT_TRUE(api::accepts_encoding("GZIP;q=0.5", "gzip"));
  EXPECT_FALSE(api::accepts_encoding("gzip;q=0.000", "gzip"));
  EXPECT_FALSE(api::accepts_encoding("", "gzip"));
  EXPECT_FALSE(api::accepts_encoding("identity", "br"));
}

// Issue 15: a job view names the job and gives its request in brief.
TEST(Views, JobViewCarriesNameAndRequestInBrief) {
  const auto spec = api::parse_job_request(R"({"figure": "cube", "name": "lab cube",
                                               "robot": {"max_manipulations": 1}})");
  storage::JobRecord j;
  j.id = "j_0123456789abcdef";
  j.request_json = api::spec_to_json(spec).dump();
  j.source_job = "j_fedcba9876543210";
  j.created_at = 100;
  const auto list = api::job_view(j, nullptr, 200);
  EXPECT_EQ(list["name"], "lab cube");
  EXPECT_EQ(list["request"]["target"]["cubies"], 27);
  EXPECT_FALSE(list["request"]["target"].contains("cells"));  // lists stay small
  EXPECT_EQ(list["request"]["parts"]["count"], 7);
  EXPECT_EQ(list["request"]["parts"]["puzzle"], "soma");
  EXPECT_EQ(list["request"]["robot"]["max_manipulations"], 1);
  EXPECT_EQ(list["request"]["robot_brief"],
            "at most 1 regrasp per part, tilt, last part may be pushed");
  EXPECT_EQ(list["links"]["source"], "/v1/jobs/j_fedcba9876543210");
  const std::vector<storage::PlanRecord> none;
  const auto one = api::job_view(j, &none, 200);
  EXPECT_EQ(one["request"]["target"]["cells"].size(), 27u);
  EXPECT_EQ(one["request"]["layout"]["default"], true);
  EXPECT_EQ(one["request"]["layout"]["locations"].size(), 7u);
  const auto lib = api::library_view();
  bool cube = false;
  for (const auto& f : lib["figures"])
    cube = cube || (f["name"] == "cube" && f["cells"].size() == 27);
  EXPECT_TRUE(cube);
  EXPECT_FALSE(lib["puzzles"].empty());
}

TEST(PlanTransform, EveryTurnOfARealCubePlanPassesTheChecker) {
  const auto spec = api::parse_job_request(R"({"figure": "cube"})");
  PlanControl control;
  const PlanResult r =
      plan_assembly(spec.shape, spec.parts, spec.layout, spec.robot, spec.options, &control);
  ASSERT_EQ(r.status, PlanStatus::succeeded);
  ASSERT_FALSE(r.plans.empty());
  const Plan& plan = r.plans[0];
  ASSERT_FALSE(check_plan(plan).has_value());
  for (int q = 0; q < 4; ++q) {
    const TableMove m{q, {10 - 3 * q, -7 + q, 0}};
    auto moved = move_plan(plan, m);
    ASSERT_TRUE(moved) << q;
    const auto v = check_plan(*moved);
    EXPECT_FALSE(v.has_value()) << "turn " << q << ": " << (v ? to_string(*v) : "");
    EXPECT_EQ(moved->target.cells, move_cells(plan.target.cells, m));
    EXPECT_EQ(moved->centre, centre_cell(moved->target.cells));
    // A half turn reverses the pad order along both axes: pads must have been recomputed.
    if (q == 2) {
      bool differs = false;
      for (size_t i = 0; i < plan.steps.size(); ++i)
        differs |= moved->steps[i].pad_x != plan.steps[i].pad_x;
      EXPECT_TRUE(differs);
    }
  }
}

}  // namespace
}  // namespace somaplan::test
