// Recently parsed POST /v1/jobs bodies: the exact bytes of a body -> the job they parse into
// (PreparedJob: spec, stored request, keys) and the hash the idempotency check compares.
//
// Parsing, validating and keying a body is a pure function of its bytes, and for an identical
// request (a client retrying, a script re-posting a solved figure) it was most of the work of
// the "existing" answer. A hit gives what parsing again would give; the store is still asked
// about the job every time (Engine::submit), so a job whose stored state changed is never
// answered stale.
//
// Contract:
// - find() returns the entry add() stored for exactly these bytes, or null; thread-safe.
// - At most `capacity` entries, each body at most `max_body` bytes (longer ones are not kept):
//   the least recently found or added entry goes first.
// - Only bodies that parsed are added: a refused body is parsed (and refused) every time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>

#include "somaplan/server/engine.h"

namespace somaplan::server {

class RequestMemo {
 public:
  struct Entry {
    PreparedJob job;
    std::string body_hash;  // sha256_hex(job.request_json)
  };

  explicit RequestMemo(size_t capacity = 64, size_t max_body = 64 * 1024);

  std::shared_ptr<const Entry> find(std::string_view body);
  void add(std::string_view body, std::shared_ptr<const Entry> entry);
  size_t size() const;

 private:
  struct Slot {
    std::shared_ptr<const Entry> entry;
    uint64_t used;  // the tick of the last find() or add()
  };
  const size_t capacity_;
  const size_t max_body_;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Slot> slots_;
  uint64_t tick_ = 0;
};

}  // namespace somaplan::server
