// Fetching a plan's VAL II program from somaplan-daemon (docs/api.md) and verifying that the
// bytes are the ones the daemon meant: the response carries a SHA-256 of its body, and the
// client recomputes it.
//
// Digest headers accepted (the first present wins), every one a SHA-256 of the body exactly:
//   X-Content-SHA256: <64 hex>
//   Content-Digest: sha-256=:<base64>:      (RFC 9530)
//   Digest: SHA-256=<base64>                 (RFC 3230)
//   ETag: "<64 hex>" or "sha256-<64 hex>"   (a strong ETag that is the body's SHA-256)
// A response with none of them is refused when require_digest is set, else accepted with a
// warning (note), so the check is in force as soon as the daemon sends one.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "client/http.h"
#include "somaplan/api/planned_for.h"

namespace somaplan::client {

enum class FetchBy { job, plan, shape };

struct FetchRequest {
  ServerUrl server;
  std::string token;
  FetchBy by = FetchBy::plan;
  std::string id;      // job id, plan id or shape hash
  bool module = true;  // ?format=module (the .V2 module) or the plain text
  bool require_digest = false;
  std::chrono::milliseconds wait{0};  // for a job: how long to wait for it to finish
  // The cell the program is for (--robot, --cubit-mm, --settings-hash). A shape's plans span
  // every cell it was planned for, so by shape this is required and sent as the list's filter,
  // and an answer that still holds more than one settings hash is refused, naming them. By job
  // or plan, when given, the plan's own planned_for must match it.
  api::PlanFilter cell;
};

struct Fetched {
  std::string plan_id;
  std::string text;           // the program, as served
  std::string sha256;         // of text, computed here
  std::string digest_header;  // the header that carried the daemon's digest, "" if none
};

class FetchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The daemon's digest of the body as lower-case hex, and the header it came from.
struct Digest {
  std::string header;
  std::string hex;
};
std::optional<Digest> response_digest(const HttpResponse& response);

// The cell in words for messages: "cubit 25 mm, robot hash 1f2e..., settings hash 9a8b...".
std::string describe_cell(const api::PlanFilter& cell);

// Resolves job / shape to a plan id, fetches the program, verifies the digest. Throws
// FetchError (HTTP status, JSON without a plan, no plan or more than one settings hash for the
// cell, a plan made for another cell, digest mismatch) or HttpError.
Fetched fetch_val2(const FetchRequest& request,
                   const std::function<void(const std::string&)>& note);

}  // namespace somaplan::client
