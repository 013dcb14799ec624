#include "somaplan/api/static_files.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "somaplan/api/error.h"

namespace somaplan::api {
namespace fs = std::filesystem;

std::string content_type_for(const std::string& path) {
  static const std::map<std::string, std::string> kTypes = {
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".ico", "image/x-icon"},
      {".webp", "image/webp"},
      {".woff", "font/woff"},
      {".woff2", "font/woff2"},
      {".ttf", "font/ttf"},
      {".txt", "text/plain; charset=utf-8"},
      {".wasm", "application/wasm"},
      {".yaml", "application/yaml"},
      {".v2", "text/plain; charset=utf-8"},
  };
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto it = kTypes.find(ext);
  return it == kTypes.end() ? "application/octet-stream" : it->second;
}

namespace {

Response not_found() {
  return error_response(404, "not_found", "no such file");
}

Response notice_page(const std::string& dir) {
  Response r;
  r.content_type = "text/html; charset=utf-8";
  r.body =
      "<!doctype html><html><head><meta charset=\"utf-8\"><title>somaplan</title></head><body>"
      "<h1>somaplan daemon</h1><p>The dashboard is not installed: no index.html in <code>" +
      dir +
      "</code>. Build it (npm run build in clients/dashboard) or pass --dashboard-dir.</p>"
      "<p>The API is under <a href=\"/v1/stats\">/v1</a>; see docs/api.md.</p></body></html>\n";
  return r;
}

}  // namespace

bool accepts_encoding(const std::string& header, const std::string& coding) {
  std::stringstream ss(header);
  bool star = false;
  for (std::string item; std::getline(ss, item, ',');) {
    std::string name = item.substr(0, item.find(';'));
    std::string params = item.find(';') == std::string::npos ? "" : item.substr(item.find(';') + 1);
    auto trim = [](std::string& s) {
      s.erase(0, s.find_first_not_of(" \t"));
      s.erase(s.find_last_not_of(" \t") + 1);
    };
    trim(name);
    for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    params.erase(std::remove(params.begin(), params.end(), ' '), params.end());
    const bool refused =
        params.rfind("q=0", 0) == 0 && params.find_first_not_of("0.", 2) == std::string::npos;
    if (name == coding) return !refused;
    if (name == "*") star = !refused;
  }
  return star;
}

Response serve_static(const std::string& dir, const std::string& request_path,
                      const std::string& accept_encoding) {
  std::string decoded;
  if (!percent_decode(request_path, decoded, false)) return not_found();
  std::vector<std::string> segments;
  std::stringstream ss(decoded.size() > 1 ? decoded.substr(1) : "");
  for (std::string seg; std::getline(ss, seg, '/');) segments.push_back(seg);
  for (size_t i = 0; i < segments.size(); ++i) {
    const std::string& s = segments[i];
    if (s == ".." || s == "." || s.find('\0') != std::string::npos ||
        s.find('\\') != std::string::npos || (s.empty() && i + 1 < segments.size()))
      return not_found();
  }
  const fs::path root(dir);
  std::error_code ec;
  const bool have_dashboard = !dir.empty() && fs::is_regular_file(root / "index.html", ec);
  if (!have_dashboard) {
    if (decoded == "/" || decoded == "/index.html") return notice_page(dir);
    return not_found();
  }
  fs::path file = root;
  for (const std::string& s : segments)
    if (!s.empty()) file /= s;
  if (fs::is_directory(file, ec)) file /= "index.html";
  if (!fs::is_regular_file(file, ec)) return not_found();
  Response r;
  r.content_type = content_type_for(file.string());
  // The precompressed copy the client accepts, best first.
  fs::path send = file;
  bool has_copy = false;
  for (const char* coding : {"br", "gzip"}) {
    const fs::path copy = file.string() + (std::string(coding) == "br" ? ".br" : ".gz");
    if (!fs::is_regular_file(copy, ec)) continue;
    has_copy = true;
    if (send == file && accepts_encoding(accept_encoding, coding)) {
      send = copy;
      r.headers.emplace_back("Content-Encoding", coding);
    }
  }
  std::ifstream in(send, std::ios::binary);
  if (!in) return not_found();
  r.body.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (has_copy) r.headers.emplace_back("Vary", "Accept-Encoding");
  // vite names what it writes under assets/ by content hash: a changed file is a new name.
  const bool hashed = segments.size() >= 2 && segments[segments.size() - 2] == "assets";
  r.headers.emplace_back("Cache-Control", file.filename() == "index.html" ? "no-cache"
                                          : hashed ? "public, max-age=31536000, immutable"
                                                   : "public, max-age=3600");
  return r;
}

}  // namespace somaplan::api
