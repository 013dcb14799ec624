#include "client/fetch.h"

#include <cctype>
#include <cstdio>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "somaplan/api/sha256.h"

namespace somaplan::client {

using nlohmann::json;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_hex64(const std::string& s) {
  return s.size() == 64 && s.find_first_not_of("0123456789abcdefABCDEF") == std::string::npos;
}

// Standard base64 to lower-case hex; "" when malformed.
std::string base64_to_hex(const std::string& b64) {
  static const std::string alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes;
  int bits = 0, value = 0;
  for (char c : b64) {
    if (c == '=') break;
    size_t v = alphabet.find(c);
    if (v == std::string::npos) return "";
    value = (value << 6) | static_cast<int>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes += static_cast<char>((value >> bits) & 0xff);
    }
  }
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out += hex[c >> 4];
    out += hex[c & 15];
  }
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t a = s.find_first_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a);
}

// The value of algorithm alg in a comma-separated "alg=value" list, "" when absent.
std::string digest_item(const std::string& header, const std::string& alg) {
  size_t start = 0;
  while (start <= header.size()) {
    size_t comma = header.find(',', start);
    std::string item = trim(header.substr(start, comma - start));
    size_t eq = item.find('=');
    if (eq != std::string::npos && lower(trim(item.substr(0, eq))) == alg)
      return trim(item.substr(eq + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return "";
}

std::string describe_error(const HttpResponse& r) {
  std::string what = r.body;
  try {
    json j = json::parse(r.body);
    if (j.is_object() && j.contains("error")) {
      const json& e = j["error"];
      if (e.is_string())
        what = e.get<std::string>();
      else if (e.is_object() && e.contains("message") && e["message"].is_string())
        what = e["message"].get<std::string>();
      else
        what = e.dump();
    }
  } catch (const json::exception&) {
  }
  if (what.size() > 300) what = what.substr(0, 300) + "...";
  return "HTTP " + std::to_string(r.status) + (what.empty() ? "" : ": " + what);
}

json get_json(const FetchRequest& req, const std::string& target) {
  HttpResponse r = http_request(req.server, "GET", target, req.token);
  if (r.status != 200) throw FetchError("GET " + target + " failed: " + describe_error(r));
  try {
    return json::parse(r.body);
  } catch (const json::exception& e) {
    throw FetchError("GET " + target + " did not answer JSON: " + e.what());
  }
}

std::string id_of(const json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  if (j.is_object())
    for (const char* k : {"plan_id", "id"})
      if (j.contains(k)) return id_of(j[k]);
  return "";
}

// The first plan id a job or shape answer names: "plan_id", "plan_ids"[0], "plans"[0] (an id or
// an object with "id"/"plan_id"), or a bare array of those.
std::string first_plan_id(const json& j) {
  if (j.is_array()) return j.empty() ? "" : id_of(j.front());
  if (!j.is_object()) return "";
  if (j.contains("plan_id")) return id_of(j["plan_id"]);
  for (const char* k : {"plan_ids", "plans"})
    if (j.contains(k) && j[k].is_array() && !j[k].empty()) return id_of(j[k].front());
  if (j.contains("result") && j["result"].is_object()) return first_plan_id(j["result"]);
  return "";
}

std::string job_state(const json& j) {
  for (const char* k : {"state", "status"})
    if (j.is_object() && j.contains(k) && j[k].is_string()) return lower(j[k].get<std::string>());
  return "";
}

std::string query_of(const api::PlanFilter& cell) {
  std::string q;
  if (!cell.settings_hash.empty()) q += "&settings_hash=" + cell.settings_hash;
  if (!cell.robot_hash.empty()) q += "&robot_hash=" + cell.robot_hash;
  if (cell.cubit_mm) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", *cell.cubit_mm);
    q += std::string("&cubit_mm=") + buf;
  }
  return q;
}

// Every plan of the shape the daemon lists for this query (following next_cursor).
std::vector<json> shape_plans(const FetchRequest& req, const std::string& query) {
  std::vector<json> out;
  std::string cursor;
  for (int page = 0; page < 1000; ++page) {
    const std::string target = "/v1/shapes/" + req.id + "/plans?limit=500" + query +
                               (cursor.empty() ? "" : "&cursor=" + cursor);
    const json j = get_json(req, target);
    if (!j.is_object() || !j.contains("plans") || !j["plans"].is_array())
      throw FetchError("GET " + target + " did not answer a list of plans");
    for (const json& p : j["plans"]) out.push_back(p);
    if (!j.contains("next_cursor") || !j["next_cursor"].is_string()) break;
    cursor = j["next_cursor"].get<std::string>();
  }
  return out;
}

// One line per settings hash: what it was planned for and how many plans.
std::string choices_of(const std::vector<json>& plans) {
  std::map<std::string, std::pair<std::string, int>> by_hash;  // hash -> (words, plans)
  for (const json& p : plans) {
    const json pf = p.value("planned_for", json(nullptr));
    const std::string hash = pf.is_object() ? pf.value("settings_hash", "?") : "?";
    auto& [words, n] = by_hash[hash];
    if (words.empty() && pf.is_object()) {
      const json parts = pf.value("parts", json::object());
      const json puzzle = parts.value("puzzle", json(nullptr));
      words = pf.value("robot_brief", "") + "; parts " +
              (puzzle.is_string() ? puzzle.get<std::string>()
                                  : std::to_string(parts.value("count", 0)) + " of their own") +
              "; layout " + pf.value("layout", json::object()).value("origin", "?");
    }
    ++n;
  }
  std::string out;
  for (const auto& [hash, what] : by_hash)
    out += "\n  --settings-hash " + hash + "  (" +
           (what.first.empty() ? "not readable" : what.first) + "; " + std::to_string(what.second) +
           (what.second == 1 ? " plan)" : " plans)");
  return out;
}

// By shape: the best plan (lowest rank) of the one settings hash the cell's filter leaves.
std::string plan_of_shape(const FetchRequest& req,
                          const std::function<void(const std::string&)>& note) {
  if (req.cell.empty())
    throw FetchError(
        "--shape needs the settings of the cell the program is for: --robot FILE, "
        "--cubit-mm MM or --settings-hash HASH (the daemon keeps a shape's plans "
        "for every cell it was planned for; GET /v1/shapes/" +
        req.id + "/plans lists them with their planned_for)");
  const std::vector<json> plans = shape_plans(req, query_of(req.cell));
  if (plans.empty()) {
    const std::vector<json> all = shape_plans(req, "");
    if (all.empty()) throw FetchError("the daemon knows no plan for shape " + req.id);
    throw FetchError("the daemon has no plan of shape " + req.id + " for " +
                     describe_cell(req.cell) + "; it has plans for:" + choices_of(all));
  }
  std::set<std::string> hashes;
  for (const json& p : plans) {
    const json pf = p.value("planned_for", json(nullptr));
    hashes.insert(pf.is_object() ? pf.value("settings_hash", "?") : "?");
  }
  if (hashes.size() > 1)
    throw FetchError("shape " + req.id + " has plans for " + std::to_string(hashes.size()) +
                     " different settings that match " + describe_cell(req.cell) +
                     ", so which program is meant is ambiguous; choose one:" + choices_of(plans));
  const json* best = nullptr;
  for (const json& p : plans)
    if (!best || p.value("rank", 0) < best->value("rank", 0)) best = &p;
  std::string id = id_of(*best);
  if (id.empty())
    throw FetchError("the daemon listed a plan of shape " + req.id + " without an id");
  if (note)
    note("shape " + req.id + ": plan " + id + " for settings hash " + *hashes.begin() + " (" +
         std::to_string(plans.size()) + (plans.size() == 1 ? " plan" : " plans") +
         " for this cell)");
  return id;
}

// By job or plan with the cell given: the plan's own planned_for must match it.
void check_plan_cell(const FetchRequest& req, const std::string& plan_id) {
  if (req.cell.empty() || req.by == FetchBy::shape) return;
  const json pf = api::planned_for(get_json(req, "/v1/plans/" + plan_id));
  if (!api::plan_matches(req.cell, pf))
    throw FetchError("plan " + plan_id + " was planned for " +
                     (pf.is_object() ? pf.value("robot_brief", "") + " (settings hash " +
                                           pf.value("settings_hash", "") + ")"
                                     : std::string("settings the client cannot read")) +
                     ", not for " + describe_cell(req.cell));
}

std::string resolve_plan_id(const FetchRequest& req,
                            const std::function<void(const std::string&)>& note) {
  if (req.by == FetchBy::plan) return req.id;
  if (req.by == FetchBy::shape) return plan_of_shape(req, note);
  const std::string target = "/v1/jobs/" + req.id;
  const auto deadline = std::chrono::steady_clock::now() + req.wait;
  std::string last;
  for (;;) {
    json j = get_json(req, target);
    const std::string state = job_state(j);
    std::string id = first_plan_id(j);
    if (!id.empty() && (state.empty() || state == "succeeded" || state == "done" ||
                        state == "finished" || state == "complete" || state == "completed"))
      return id;
    if (state == "failed" || state == "no_plan" || state == "cancelled" || state == "bored" ||
        state == "error") {
      std::string why = j.contains("error") ? j["error"].dump() : "";
      throw FetchError("job " + req.id + " ended " + state + " without a plan" +
                       (why.empty() ? "" : ": " + why));
    }
    if (state != last && note) note("job " + req.id + " is " + (state.empty() ? "?" : state));
    last = state;
    if (std::chrono::steady_clock::now() >= deadline)
      throw FetchError("job " + req.id + " has no plan yet (state " +
                       (state.empty() ? "unknown" : state) + "); use --wait SECONDS");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

}  // namespace

std::string describe_cell(const api::PlanFilter& cell) {
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  if (cell.cubit_mm) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "cubit %g mm", *cell.cubit_mm);
    add(buf);
  }
  if (!cell.robot_hash.empty()) add("robot hash " + cell.robot_hash);
  if (!cell.settings_hash.empty()) add("settings hash " + cell.settings_hash);
  return out.empty() ? "any cell" : out;
}

std::optional<Digest> response_digest(const HttpResponse& r) {
  if (std::string v = trim(r.header("x-content-sha256")); !v.empty())
    return Digest{"X-Content-SHA256", lower(v)};
  if (std::string v = r.header("content-digest"); !v.empty()) {
    std::string item = digest_item(v, "sha-256");
    if (item.size() >= 2 && item.front() == ':' && item.back() == ':')
      item = item.substr(1, item.size() - 2);
    if (!item.empty()) return Digest{"Content-Digest", base64_to_hex(item)};
  }
  if (std::string v = r.header("digest"); !v.empty()) {
    std::string item = digest_item(v, "sha-256");
    if (!item.empty()) return Digest{"Digest", base64_to_hex(item)};
  }
  if (std::string v = trim(r.header("etag")); !v.empty()) {
    if (v.rfind("W/", 0) == 0) return std::nullopt;  // a weak ETag promises no bytes
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
    if (v.rfind("sha256-", 0) == 0) v = v.substr(7);
    if (is_hex64(v)) return Digest{"ETag", lower(v)};
  }
  return std::nullopt;
}

Fetched fetch_val2(const FetchRequest& req, const std::function<void(const std::string&)>& note) {
  Fetched out;
  out.plan_id = resolve_plan_id(req, note);
  check_plan_cell(req, out.plan_id);
  const std::string target =
      "/v1/plans/" + out.plan_id + "/val2" + (req.module ? "?format=module" : "");
  HttpResponse r = http_request(req.server, "GET", target, req.token);
  if (r.status != 200) throw FetchError("GET " + target + " failed: " + describe_error(r));
  out.text = r.body;
  out.sha256 = api::sha256_hex(r.body);  // the daemon's own SHA-256, shared
  std::optional<Digest> d = response_digest(r);
  if (!d) {
    if (req.require_digest)
      throw FetchError("GET " + target +
                       ": the daemon sent no content digest "
                       "(X-Content-SHA256, Content-Digest, Digest or a SHA-256 ETag) and "
                       "--require-digest is set");
    if (note)
      note("warning: the daemon sent no content digest; SHA-256 of the program is " + out.sha256 +
           " (not verified)");
    return out;
  }
  if (d->hex != out.sha256)
    throw FetchError("content digest mismatch for plan " + out.plan_id + ": " + d->header +
                     " says " + d->hex + ", the " + std::to_string(r.body.size()) +
                     " bytes received hash to " + out.sha256);
  out.digest_header = d->header;
  return out;
}

}  // namespace somaplan::client
