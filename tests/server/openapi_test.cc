// docs/openapi.json against the running server: the same routes both ways, every documented
// operation answers (not 404/405), and 2xx JSON bodies carry the documented required keys.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "somaplan/api/routes.h"
#include "support.h"

namespace somaplan::test {
namespace {

json load_openapi() {
  std::ifstream in(source_dir() + "/docs/openapi.json");
  return json::parse(in);
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

const std::set<std::string> kMethods = {"get", "post", "put", "patch", "delete"};

// Follows $ref and allOf; collects the required keys at the top level.
void required_keys(const json& doc, const json& schema, std::set<std::string>& out) {
  if (schema.contains("$ref")) {
    std::string ref = schema["$ref"];  // "#/components/schemas/X"
    return required_keys(doc, doc["components"]["schemas"][ref.substr(ref.rfind('/') + 1)], out);
  }
  if (schema.contains("required"))
    for (const auto& k : schema["required"]) out.insert(k.get<std::string>());
  if (schema.contains("allOf"))
    for (const auto& s : schema["allOf"]) required_keys(doc, s, out);
}

TEST(OpenApi, RoutesMatchBothWays) {
  const json doc = load_openapi();
  std::set<std::pair<std::string, std::string>> documented, served;
  for (const auto& [path, item] : doc["paths"].items())
    for (const auto& [method, op] : item.items())
      if (kMethods.count(method)) documented.insert({upper(method), path});
  for (const auto& r : api::routes()) served.insert({r.method, r.pattern});
  served.insert({"GET", "/"});  // the dashboard's static files
  for (const auto& d : documented)
    EXPECT_TRUE(served.count(d)) << "documented, not served: " << d.first << ' ' << d.second;
  for (const auto& s : served)
    EXPECT_TRUE(documented.count(s)) << "served, not documented: " << s.first << ' ' << s.second;
}

TEST(OpenApi, EveryOperationAnswersWithTheDocumentedKeys) {
  const json doc = load_openapi();
  TestServer s;
  auto sub = post_json(s.port, "/v1/jobs", {{"figure", "cube"}});
  ASSERT_EQ(sub.status, 202);
  const json job = wait_for_job(s.port, sub.body_json()["id"]);
  ASSERT_EQ(job["state"], "succeeded");
  const std::map<std::string, std::string> plan_or_job = {
      {"/v1/plans/", job["plans"][0].get<std::string>()},
      {"/v1/jobs/", job["id"].get<std::string>()}};

  int checked = 0;
  for (const auto& [path, item] : doc["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      if (!kMethods.count(method)) continue;
      std::string target = path;
      if (auto p = target.find("{hash}"); p != std::string::npos)
        target.replace(p, 6, job["shape_hash"].get<std::string>());
      if (auto p = target.find("{id}"); p != std::string::npos)
        target.replace(p, 4, plan_or_job.at(target.substr(0, p)));
      HttpResult r;
      if (method == "post")
        r = post_json(s.port, target, {{"shape", {{"cells", cube_cells(9, 9)}}}});
      else
        r = http(s.port, upper(method), target);
      EXPECT_NE(r.status, 404) << method << ' ' << target;
      EXPECT_NE(r.status, 405) << method << ' ' << target;
      const std::string code = std::to_string(r.status);
      ASSERT_TRUE(op["responses"].contains(code))
          << method << ' ' << path << " answered undocumented " << code << ": " << r.body;
      const json& documented = op["responses"][code];
      if (!documented.contains("content") || !documented["content"].contains("application/json"))
        continue;
      EXPECT_EQ(r.header("content-type"), "application/json") << method << ' ' << path;
      std::set<std::string> keys;
      required_keys(doc, documented["content"]["application/json"]["schema"], keys);
      const json body = r.body_json();
      for (const auto& k : keys)
        EXPECT_TRUE(body.contains(k)) << method << ' ' << path << " lacks " << k;
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

}  // namespace
}  // namespace somaplan::test
