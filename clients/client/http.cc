#include "client/http.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/version.hpp>
#include <cctype>

#include "somaplan/core/errors.h"

namespace somaplan::client {

namespace beast = boost::beast;
namespace http = boost::beast::http;
using tcp = boost::asio::ip::tcp;

ServerUrl parse_server_url(const std::string& url) {
  const std::string scheme = "http://";
  if (url.rfind("https://", 0) == 0)
    throw InputError("bad_server", "--server",
                     "'" + url + "': https is not supported; use http:// on a trusted network");
  if (url.rfind(scheme, 0) != 0)
    throw InputError("bad_server", "--server", "'" + url + "' is not an http:// URL");
  std::string rest = url.substr(scheme.size());
  ServerUrl s;
  size_t slash = rest.find('/');
  std::string authority = rest.substr(0, slash);
  if (slash != std::string::npos) {
    s.prefix = rest.substr(slash);
    while (!s.prefix.empty() && s.prefix.back() == '/') s.prefix.pop_back();
  }
  if (!authority.empty() && authority.front() == '[') {  // [IPv6]:port
    size_t close = authority.find(']');
    if (close == std::string::npos)
      throw InputError("bad_server", "--server", "'" + url + "' has an unclosed '['");
    s.host = authority.substr(1, close - 1);
    s.port = close + 1 < authority.size() && authority[close + 1] == ':'
                 ? authority.substr(close + 2)
                 : "80";
  } else if (size_t colon = authority.rfind(':'); colon != std::string::npos) {
    s.host = authority.substr(0, colon);
    s.port = authority.substr(colon + 1);
  } else {
    s.host = authority;
    s.port = "80";
  }
  if (s.host.empty() || s.port.empty() ||
      s.port.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("bad_server", "--server", "'" + url + "' has no valid host:port");
  return s;
}

std::string HttpResponse::header(const std::string& lower_name) const {
  auto it = headers.find(lower_name);
  return it == headers.end() ? "" : it->second;
}

HttpResponse http_request(const ServerUrl& server, const std::string& method,
                          const std::string& target, const std::string& token,
                          const std::string& body, const std::string& content_type,
                          std::chrono::milliseconds timeout) {
  const std::string where = "http://" + server.host + ":" + server.port + server.prefix + target;
  try {
    boost::asio::io_context io;
    tcp::resolver resolver(io);
    beast::tcp_stream stream(io);
    stream.expires_after(timeout);
    stream.connect(resolver.resolve(server.host, server.port));
    http::request<http::string_body> req(http::string_to_verb(method), server.prefix + target, 11);
    req.set(http::field::host, server.host);
    req.set(http::field::user_agent, "somaplan-client");
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    if (!content_type.empty()) req.set(http::field::content_type, content_type);
    if (!body.empty() || method == "POST" || method == "PUT") {
      req.body() = body;
      req.prepare_payload();
    }
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(64 * 1024 * 1024);
    http::read(stream, buffer, parser);
    auto& res = parser.get();
    HttpResponse out;
    out.status = static_cast<int>(res.result_int());
    for (const auto& field : res) {
      std::string name(field.name_string());
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      out.headers[name] = std::string(field.value());
    }
    out.body = std::move(res.body());
    beast::error_code ec;
    stream.socket().shutdown(tcp::socket::shutdown_both, ec);
    return out;
  } catch (const boost::system::system_error& e) {
    throw HttpError(method + " " + where + ": " + e.code().message());
  }
}

}  // namespace somaplan::client
