// The job store: jobs, their plans and the solutions found, in one SQLite file.
//
// Contract:
// - WAL mode; every write goes through one writer connection under a mutex and runs in
//   BEGIN IMMEDIATE ... COMMIT, so a function that returns has committed (a 202 sent after
//   submit() returns survives a crash). Reads use a pool of read-only connections and run
//   concurrently with the writer.
// - The queue never deletes a job when a worker takes it: lease_next() marks it running with a
//   lease (owner + expiry). recover() at start-up and requeue_expired() put running jobs whose
//   lease is gone back to queued, so every accepted job eventually finishes.
// - Schema changes are migrations keyed by PRAGMA user_version (schema.cc).
// Errors from SQLite are StoreError (a bug or a broken disk, not bad input).
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "somaplan/storage/records.h"

namespace somaplan::storage {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class SubmitKind {
  created,              // a new row was inserted
  existing,             // an identical request's live job was returned (no new row)
  idempotent_replay,    // same Idempotency-Key, same body: the job it created
  idempotent_conflict,  // same Idempotency-Key, different body
  queue_full,           // too many queued jobs; nothing inserted
};

struct SubmitOutcome {
  SubmitKind kind = SubmitKind::created;
  JobRecord job;  // the inserted or existing job (empty on queue_full)
};

enum class CancelKind { not_found, cancelled, requested, finished };

struct CancelOutcome {
  CancelKind kind = CancelKind::not_found;
  JobRecord job;
};

struct JobFilter {
  std::string state;      // "" = any
  int64_t after_seq = 0;  // cursor: only jobs with seq > after_seq
  int limit = 50;
};

// What a request with an Idempotency-Key was answered (every answer records its key).
struct IdempotencyRecord {
  std::string key;
  std::string body_hash;  // of the request that first used the key
  std::string job_id;     // the job answered; "" when the answer was an error
  std::string answer;     // "created", "existing", or "error <status>"
  double created_at = 0;
};

struct RecoverCounts {
  int requeued = 0;
  int cancelled = 0;  // running with cancel requested: finished as cancelled
};

class Store {
 public:
  // Opens (creating if needed) and migrates. busy_timeout_ms applies to every connection.
  static std::unique_ptr<Store> open(const std::string& path, int busy_timeout_ms = 5000);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  int schema_version() const;
  static int latest_schema_version();

  // --- writes (serialised) ---

  // Inserts job unless: idem_key already used (replay or conflict), a job with the same
  // exact_key exists that is not failed/cancelled (existing), or job.state is queued and
  // max_queued jobs are already queued (queue_full; max_queued <= 0 = no limit). plans and
  // solutions (for a job answered from the cache) go in the same transaction. A created or
  // existing answer records idem_key (with job.idem_body) in the same transaction; queue_full,
  // a passing condition, records nothing.
  SubmitOutcome submit(JobRecord job, int max_queued, const std::vector<PlanRecord>& plans = {},
                       const std::vector<SolutionRecord>& solutions = {});

  // A request with idem_key answered with an error: records the key with body_hash (the first
  // answer of a key stands; a later one changes nothing).
  void record_idempotent_error(const std::string& idem_key, const std::string& body_hash,
                               int status, double now);

  // Takes the oldest queued job: state running, lease to owner until lease_expires, attempts+1,
  // started_at = now.
  std::optional<JobRecord> lease_next(const std::string& owner, double now, double lease_expires);

  // Progress while running; also extends the lease. False when the lease is no longer owner's.
  bool heartbeat(const std::string& id, const std::string& owner, double lease_expires,
                 const std::string& stage, uint64_t solutions_examined, uint64_t plans_found);

  // Ends a running job (terminal state) with its plans and solutions. False (nothing written)
  // when owner no longer holds the lease.
  bool finish(const std::string& id, const std::string& owner, const std::string& state, double now,
              uint64_t solutions_examined, uint64_t plans_found, const std::string& error_json,
              const std::vector<PlanRecord>& plans, const std::vector<SolutionRecord>& solutions,
              const std::string& source_job = "", const std::string& outcome_json = "");

  // Gives a running job back to the queue (drain at shutdown).
  bool requeue(const std::string& id, const std::string& owner);

  // Running jobs whose lease expired before now go back to queued. Returns how many.
  int requeue_expired(double now);

  // Start-up: every running job is orphaned (one daemon per database): back to queued, or
  // cancelled if a cancel had been requested.
  RecoverCounts recover(double now);

  // Queued: cancelled at once. Running: cancel_requested set (the worker stops it). Terminal:
  // finished (nothing changes).
  CancelOutcome cancel(const std::string& id, double now);

  // --- reads (concurrent) ---
  std::optional<JobRecord> job(const std::string& id) const;
  std::vector<JobRecord> jobs(const JobFilter& filter) const;
  // The newest succeeded job with this input_key (the cache), if any.
  std::optional<JobRecord> succeeded_by_input_key(const std::string& input_key) const;
  bool cancel_requested(const std::string& id) const;
  std::optional<IdempotencyRecord> idempotency(const std::string& idem_key) const;

  std::optional<PlanRecord> plan(const std::string& id) const;
  std::vector<PlanRecord> plans_of_job(const std::string& job_id) const;
  // Plans of a shape in insertion order; after_seq is the paging cursor (0 = from the start).
  std::vector<PlanRecord> plans_of_shape(const std::string& shape_hash, int64_t after_seq,
                                         int limit) const;
  std::vector<SolutionRecord> solutions_of_shape(const std::string& shape_hash, int64_t after_seq,
                                                 int limit) const;

  std::vector<std::pair<std::string, int64_t>> count_by_state() const;
  int64_t count_in_state(const std::string& state) const;
  int64_t count_cache_answered() const;
  // Planning durations (finished - started) of the last n jobs that ran the planner.
  std::vector<double> recent_plan_seconds(int n) const;
  // "ok" when PRAGMA integrity_check says so, else its first message.
  std::string integrity_check() const;

 private:
  struct Impl;
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace somaplan::storage
