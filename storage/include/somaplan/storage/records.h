// The rows of the job store as plain data. Times are Unix seconds (0 = not yet).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace somaplan::storage {

// Job states as stored and as the API names them.
inline constexpr const char* kQueued = "queued";
inline constexpr const char* kRunning = "running";
inline constexpr const char* kSucceeded = "succeeded";
inline constexpr const char* kNoPlan = "no_plan";
inline constexpr const char* kBored = "bored";
inline constexpr const char* kFailed = "failed";
inline constexpr const char* kCancelled = "cancelled";

bool is_terminal_state(const std::string& state);
bool is_known_state(const std::string& state);

struct JobRecord {
  int64_t seq = 0;  // insertion order; the paging cursor
  std::string id;   // "j_" + 16 hex digits
  std::string state = kQueued;
  std::string request_json;  // the resolved request (explicit parts, layout, robot, options)
  std::string input_key;     // hash of the request with the shape in canonical form (cache key)
  std::string exact_key;     // hash of the request as given (dedup key)
  std::string shape_hash;    // hash of the canonical shape alone
  std::string idem_key;      // Idempotency-Key header ("" = none)
  std::string idem_body;     // hash of the body that came with idem_key
  double created_at = 0, started_at = 0, finished_at = 0;
  std::string lease_owner;  // worker holding a running job
  double lease_expires = 0;
  std::string stage;  // planner stage while running
  // Progress; within one attempt each only goes up (a new attempt starts again from 0).
  uint64_t solutions_examined = 0;
  uint64_t plans_found = 0;   // plans listed so far (anytime: published while running)
  double work_fraction = -1;  // estimate of the search done, 0..1; negative = not known
  bool best_proven = false;   // the search ended complete: the rank-0 plan is the best
  int attempts = 0;           // times a worker took it (more than 1 after a crash or drain)
  bool cancel_requested = false;
  std::string error_json;  // {"code","message","details"} or ""
  std::string source_job;  // answered from the cache: the job whose plans were transformed
  // The planner's account of a finished run: solutions examined, bored, failures by reason
  // (assembly.h Failure), plans refused. "" before a run ends or when answered from the cache.
  std::string outcome_json;
  std::string client;  // who submitted it ("token:..." or "addr:..."; "" = not known)
};

struct PlanRecord {
  int64_t seq = 0;  // insertion order; the paging cursor
  std::string id;   // "p_" + 16 hex digits
  std::string job_id;
  std::string shape_hash;
  int rank = 0;  // 0 = best
  std::string plan_json;
  double created_at = 0;
  // A plan that refers to a stored one instead of copying it: the stored plan's id and how to
  // derive this plan from it (opaque to the store; see Store::set_plan_resolver). Reads return
  // plan_json derived; writes store only the reference when source_plan is set.
  std::string source_plan;
  std::string transform_json;
};

// When a finished job was submitted, started and finished, and how it ended: the rows the
// window of GET /v1/stats reads (issue 15), without the request text.
struct JobTimes {
  std::string state;
  double created_at = 0, started_at = 0, finished_at = 0;  // started_at 0: never started
  bool from_cache = false;  // answered from another job's plans or outcome (source_job set)
};

// One fixed-position solution of a shape, as the final cells of each part (JSON text,
// {"part name": [[x,y,z],...], ...}, in the frame of the job that found it).
struct SolutionRecord {
  int64_t seq = 0;
  std::string shape_hash;
  std::string job_id;
  std::string plan_id;
  std::string key;  // dedup key within the shape
  std::string cells_json;
};

}  // namespace somaplan::storage
