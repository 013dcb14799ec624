// The client's HTTP fetch and digest check against a real socket: a one-shot HTTP server in the
// test answers with chosen headers, so each digest form, and a mismatch, go through Beast.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>
#include <thread>

#include "client/fetch.h"
#include "client/http.h"
#include "somaplan/api/sha256.h"
#include "somaplan/core/errors.h"

namespace {

namespace cl = somaplan::client;

// Serves one response per connection, `count` connections, recording the request lines.
class OneShotServer {
 public:
  OneShotServer(std::vector<std::string> responses) : responses_(std::move(responses)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("cannot bind a loopback port");
    ::listen(fd_, 4);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] {
      for (const std::string& response : responses_) {
        int c = ::accept(fd_, nullptr, nullptr);
        if (c < 0) return;
        std::string request;
        char buf[2048];
        while (request.find("\r\n\r\n") == std::string::npos) {
          ssize_t n = ::read(c, buf, sizeof buf);
          if (n <= 0) break;
          request.append(buf, static_cast<size_t>(n));
        }
        requests_.push_back(request);
        ::send(c, response.data(), response.size(), MSG_NOSIGNAL);
        ::shutdown(c, SHUT_RDWR);
        ::close(c);
      }
    });
  }
  ~OneShotServer() {
    thread_.join();
    ::close(fd_);
  }
  cl::ServerUrl url() const {
    return cl::parse_server_url("http://127.0.0.1:" + std::to_string(port_));
  }
  const std::vector<std::string>& requests() const { return requests_; }

 private:
  int fd_ = -1;
  int port_ = 0;
  std::vector<std::string> responses_;
  std::vector<std::string> requests_;
  std::thread thread_;
};

std::string response(const std::string& body, const std::string& headers) {
  return "HTTP/1.1 200 OK\r\nContent-Length: " + std::to_string(body.size()) + "\r\n" + headers +
         "Connection: close\r\n\r\n" + body;
}

const std::string kBody = ".PROGRAM plan()\n  CALL sinit()\n.END\n";

cl::FetchRequest plan_request(const OneShotServer& s) {
  cl::FetchRequest r;
  r.server = s.url();
  r.token = "tok";
  r.id = "p_1";
  return r;
}

TEST(Fetch, EveryDigestFormIsChecked) {
  const std::string hex = somaplan::api::sha256_hex(kBody);
  // base64 of the same 32 bytes
  std::string bytes;
  for (size_t i = 0; i < hex.size(); i += 2)
    bytes += static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16));
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string b64;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    b64 += alphabet[(v >> 18) & 63];
    b64 += alphabet[(v >> 12) & 63];
    b64 += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
    b64 += i + 2 < bytes.size() ? alphabet[v & 63] : '=';
  }
  const std::vector<std::pair<std::string, std::string>> forms = {
      {"X-Content-SHA256: " + hex + "\r\n", "X-Content-SHA256"},
      {"Content-Digest: sha-256=:" + b64 + ":\r\n", "Content-Digest"},
      {"Digest: SHA-256=" + b64 + "\r\n", "Digest"},
      {"ETag: \"" + hex + "\"\r\n", "ETag"},
  };
  std::vector<std::string> responses;
  responses.reserve(forms.size());
  for (const auto& f : forms) responses.push_back(response(kBody, f.first));
  OneShotServer server(responses);
  for (const auto& f : forms) {
    cl::Fetched got = cl::fetch_val2(plan_request(server), {});
    EXPECT_EQ(got.text, kBody);
    EXPECT_EQ(got.digest_header, f.second);
  }
  EXPECT_NE(server.requests()[0].find("GET /v1/plans/p_1/val2?format=module HTTP/1.1"),
            std::string::npos);
  EXPECT_NE(server.requests()[0].find("Authorization: Bearer tok"), std::string::npos);
}

TEST(Fetch, ADigestMismatchIsRefused) {
  const std::string wrong(64, 'a');
  OneShotServer server({response(kBody, "X-Content-SHA256: " + wrong + "\r\n")});
  try {
    cl::fetch_val2(plan_request(server), {});
    FAIL() << "accepted";
  } catch (const cl::FetchError& e) {
    EXPECT_EQ(std::string(e.what()),
              "content digest mismatch for plan p_1: X-Content-SHA256 says " + wrong + ", the " +
                  std::to_string(kBody.size()) + " bytes received hash to " +
                  somaplan::api::sha256_hex(kBody));
  }
}

TEST(Fetch, NoDigestWarnsOrIsRefusedOnRequest) {
  OneShotServer server({response(kBody, ""), response(kBody, "ETag: W/\"weak\"\r\n")});
  std::string warning;
  cl::Fetched got =
      cl::fetch_val2(plan_request(server), [&](const std::string& m) { warning = m; });
  EXPECT_EQ(got.digest_header, "");
  EXPECT_EQ(warning, "warning: the daemon sent no content digest; SHA-256 of the program is " +
                         somaplan::api::sha256_hex(kBody) + " (not verified)");
  cl::FetchRequest strict = plan_request(server);
  strict.require_digest = true;
  EXPECT_THROW(cl::fetch_val2(strict, {}), cl::FetchError);  // a weak ETag promises nothing
}

TEST(Fetch, ServerUrlsAreParsedOrExplained) {
  cl::ServerUrl u = cl::parse_server_url("http://[::1]:8420/somaplan/");
  EXPECT_EQ(u.host, "::1");
  EXPECT_EQ(u.port, "8420");
  EXPECT_EQ(u.prefix, "/somaplan");
  EXPECT_EQ(cl::parse_server_url("http://daemon").port, "80");
  EXPECT_THROW(cl::parse_server_url("https://daemon"), somaplan::InputError);
  EXPECT_THROW(cl::parse_server_url("daemon:80"), somaplan::InputError);
}

}  // namespace
