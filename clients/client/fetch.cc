#include "client/fetch.h"

#include <cctype>
#include <thread>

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

std::string resolve_plan_id(const FetchRequest& req,
                            const std::function<void(const std::string&)>& note) {
  if (req.by == FetchBy::plan) return req.id;
  if (req.by == FetchBy::shape) {
    const std::string target = "/v1/shapes/" + req.id + "/plans";
    std::string id = first_plan_id(get_json(req, target));
    if (id.empty()) throw FetchError("the daemon knows no plan for shape " + req.id);
    return id;
  }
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
