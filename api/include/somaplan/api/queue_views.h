// The queue's operations as the API answers them (issue 15, docs/api.md "Queue operations"):
// what each worker runs, the daemon's throughput and latency over a window of time, a bulk
// cancel's request and answer, and a job's request as a body POST /v1/jobs takes again.
//
// Plain functions of store records and the time, like views.h: every figure comes from what the
// store holds (leases, job timestamps), so a restarted daemon reports the same hour.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "somaplan/api/http.h"
#include "somaplan/storage/records.h"

namespace somaplan::api {

// The value at rank ceil(q * n) of v sorted (nearest rank; q in 0..1); 0 for an empty v.
double percentile(std::vector<double> v, double q);

// GET /v1/workers. owners[i] is the lease owner of this daemon's worker i (Engine::worker_owner);
// running are the store's running jobs. Each slot is busy with the running job it holds the
// lease of, else idle (job null); running jobs leased by no slot of this daemon (another daemon
// on the same file, or one that crashed and whose lease has not expired yet) are "elsewhere".
nlohmann::json workers_view(const std::vector<std::string>& owners,
                            const std::vector<storage::JobRecord>& running, double now);

inline constexpr int kDefaultWindowS = 3600;
inline constexpr int kMaxWindowS = 86400;
inline constexpr int kBucketS = 60;  // the throughput's buckets: one a minute

// ?window=S: whole seconds from kBucketS to kMaxWindowS; kDefaultWindowS when absent. Throws
// ApiError 400 bad_query naming "window".
int window_seconds(const Request& req);

// The "window" object of GET /v1/stats over [until - seconds, until): jobs finished by state,
// how many were answered from the cache, finished jobs per minute (oldest minute first), and
// p50/p95 of the time queued (created to started, jobs that started), of the run (started to
// finished, jobs a worker planned itself) and of the whole (created to finished).
// finished: the store's Store::finished_between(until - seconds, until).
nlohmann::json stats_window_view(const std::vector<storage::JobTimes>& finished, int seconds,
                                 double until);

inline constexpr size_t kMaxBulkIds = 500;

// POST /v1/jobs:cancel's body {"ids": ["j_...", ...]}: 1 to kMaxBulkIds job ids, each of the
// form "j_" + 16 hex digits, none twice. Throws InputError naming the place ("ids[3]").
std::vector<std::string> parse_bulk_cancel(std::string_view body);

// One id's line of the bulk cancel's answer: result "cancelled" (it was queued), "requested"
// (running: the worker stops it), "finished" (already ended; state says how) or "not_found",
// with the status DELETE /v1/jobs/{id} would have answered (200, 202, 409, 404).
struct CancelLine {
  std::string id;
  std::string result;
  int status = 0;
  std::string state;  // "" for not_found
};
nlohmann::json bulk_cancel_view(const std::vector<CancelLine>& lines);

// GET /v1/jobs/{id}/request: the request a job was planned with (its stored, resolved form,
// storage::JobRecord::request_json) as a body for POST /v1/jobs, as short as it can be: a
// library figure by name, a library part set by name and left out when it is the default one,
// the default layout left out, only the robot settings and options that differ from the
// defaults. POSTed again it is the same request (same exact key: disposition existing while
// that job stands). Throws ApiError 422 bad_stored_request for a stored text it cannot read.
nlohmann::json request_body(const std::string& request_json);

}  // namespace somaplan::api
