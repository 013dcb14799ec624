// Issue 12 item 9: every number of robot, layout and options has a physical range; outside it the
// request is refused with 400 out_of_range naming the field and the range, and docs/openapi.json
// states the same range.
#include <gtest/gtest.h>

#include <fstream>

#include "somaplan/api/ranges.h"
#include "support.h"

namespace somaplan::test {
namespace {

json cube_with(const std::string& group, const std::string& key, const json& value) {
  return {{"figure", "cube"}, {group, {{key, value}}}};
}

TEST(Ranges, NumbersOutsideTheirPhysicalRangeAre400NamingFieldAndRange) {
  TestServer::Options o;
  o.workers = 0;  // nothing is planned: an accepted request stays queued
  TestServer s(o);
  struct Case {
    std::string group, key;
    json value;
  };
  const std::vector<Case> refused = {
      {"robot", "cubit_mm", 1e308},
      {"robot", "cubit_mm", 0.001},
      {"robot", "pad_cubits", 3},
      {"robot", "grip_depth_cubits", 40},
      {"robot", "finger_spring_cubits", 9},
      {"robot", "drop_cubits", 1e9},
      {"robot", "max_manipulations", 17},
      {"robot", "wrist_roll_min_deg", -3000},
      {"robot", "wrist_roll_max_deg", 3000},
      {"robot", "solution_budget_s", 1e12},
      {"robot", "job_deadline_s", 1e300},
      {"options", "best_k", 1e30},
      {"options", "deadline_s", 1e9},
      {"options", "solution_budget_s", 1e-9},
      {"options", "max_solutions", 1e20},
  };
  for (const Case& c : refused) {
    const std::string field = c.group + "." + c.key;
    const auto r = post_json(s.port, "/v1/jobs", cube_with(c.group, c.key, c.value));
    EXPECT_EQ(r.status, 400) << field << " = " << c.value << " -> " << r.body.substr(0, 300);
    const json b = r.body_json();
    ASSERT_TRUE(b.is_object()) << r.body;
    EXPECT_EQ(b["error"]["code"], "out_of_range") << field << ": " << r.body;
    EXPECT_EQ(b["error"]["details"]["where"], field) << r.body;
    const api::FieldRange* range = api::find_range(field);
    ASSERT_NE(range, nullptr) << field;
    EXPECT_NE(b["error"]["message"].get<std::string>().find(api::range_text(*range)),
              std::string::npos)
        << "the message names the range: " << r.body;
  }
  // Every bound itself is accepted.
  for (const api::FieldRange& range : api::field_ranges()) {
    const std::string field = range.field;
    const size_t dot = field.find('.');
    if (dot == std::string::npos || field.find('[') != std::string::npos) continue;
    const std::string group = field.substr(0, dot), key = field.substr(dot + 1);
    for (double v : {range.min, range.max}) {
      json value = range.integer ? json(static_cast<int64_t>(v)) : json(v);
      json body = cube_with(group, key, value);
      if (key == "wrist_roll_min_deg") body["robot"]["wrist_roll_max_deg"] = 720;
      if (key == "wrist_roll_max_deg") body["robot"]["wrist_roll_min_deg"] = -720;
      const auto r = post_json(s.port, "/v1/jobs", body);
      EXPECT_TRUE(r.status == 202 || r.status == 200) << field << " = " << v << ": " << r.body;
    }
  }
  // A presented cell coordinate outside the plan's range is named too.
  json layout = json::array();
  layout.push_back(
      {{"part", "vee"}, {"location", "b2"}, {"cells", {{0, 0, 0}, {1, 0, 0}, {0, 0, 100000}}}});
  const auto r = post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"layout", layout}});
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(r.body_json()["error"]["code"], "out_of_range") << r.body;
  EXPECT_EQ(r.body_json()["error"]["details"]["where"], "layout[0].cells[2][2]") << r.body;
}

// The OpenAPI file states each field's range exactly as the code enforces it.
TEST(Ranges, OpenApiStatesTheSameRanges) {
  std::ifstream in(source_dir() + "/docs/openapi.json");
  const json doc = json::parse(in);
  const json& request = doc["components"]["schemas"]["JobRequest"]["properties"];
  for (const api::FieldRange& range : api::field_ranges()) {
    const std::string field = range.field;
    json schema;
    if (field == "layout[].cells[][]") {
      // layout is a list of presentations or "advise" (oneOf); the list states the range.
      const json& list =
          request["layout"].contains("oneOf") ? request["layout"]["oneOf"][0] : request["layout"];
      schema = list["items"]["properties"]["cells"]["items"]["items"];
    } else {
      const size_t dot = field.find('.');
      schema = request[field.substr(0, dot)]["properties"][field.substr(dot + 1)];
    }
    ASSERT_TRUE(schema.is_object()) << field << " is not described in docs/openapi.json";
    EXPECT_EQ(schema.value("type", ""), range.integer ? "integer" : "number") << field;
    EXPECT_EQ(schema.value("minimum", -1e300), range.min) << field;
    EXPECT_EQ(schema.value("maximum", 1e300), range.max) << field;
  }
}

}  // namespace
}  // namespace somaplan::test
