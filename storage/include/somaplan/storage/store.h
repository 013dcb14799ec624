// The job store: jobs, their plans and the solutions found, in one SQLite file.
//
// Contract:
// - WAL mode; every write goes through one writer connection under a mutex and runs in
//   BEGIN IMMEDIATE ... COMMIT, so a function that returns has committed (a 202 sent after
//   submit() returns survives a crash). Reads use a pool of read-only connections and run
//   concurrently with the writer.
// - The queue never deletes a job when a worker takes it: lease_next() marks it running with a
//   lease (owner + expiry). recover() at start-up and requeue_expired() put running jobs whose
//   lease is gone (expired, or its owner's process is gone) back to queued, so every accepted
//   job eventually finishes - or, once it has been started max_attempts times, ends failed
//   (attempts_exhausted), so a job that kills its daemon cannot loop forever.
// - open() refuses a file it cannot trust: read-only, damaged (PRAGMA quick_check), or of a
//   newer schema. Nothing is written to such a file.
// - lease_next() does not hand out a twin: a queued job whose input_key is already running waits
//   for that job (it is then answered from the original's plans, not planned again).
// - Retention: prune() deletes finished jobs by age and count, with their plans and solutions,
//   but never a job another stored plan refers to (source_plan), nor a queued or running job.
// - Schema changes are migrations keyed by PRAGMA user_version (schema.cc).
// Errors from SQLite are StoreError (a bug or a broken disk, not bad input); fault() says which
// kind, so that callers can answer a full disk differently from a bug.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "somaplan/storage/records.h"

namespace somaplan::storage {

// What went wrong underneath, as far as the caller can act on it.
enum class StoreFault {
  other,         // a bug, an I/O error
  read_only,     // the file (or its folder) cannot be written
  full,          // the disk (or the file's size limit) is full: retry once there is room
  busy,          // another process held a lock past the busy timeout
  damaged,       // quick_check or SQLite found the file damaged, or it is not a database
  schema_newer,  // written by a newer program (PRAGMA user_version above ours)
  cannot_open,   // the file or its folder is missing or not accessible
};

class StoreError : public std::runtime_error {
 public:
  explicit StoreError(const std::string& what, StoreFault fault = StoreFault::other)
      : std::runtime_error(what), fault_(fault) {}
  StoreFault fault() const { return fault_; }

 private:
  StoreFault fault_;
};

enum class SubmitKind {
  created,              // a new row was inserted
  existing,             // an identical request's live job was returned (no new row)
  idempotent_replay,    // same Idempotency-Key, same body: the job it created
  idempotent_conflict,  // same Idempotency-Key, different body
  queue_full,           // too many queued jobs; nothing inserted
  client_share_full,    // this client holds its share of the queued jobs; nothing inserted
};

// What an insert must leave room for. Every insert counts, a job answered from the cache as
// much as a queued one: while max_queued jobs are queued nothing is inserted, and while a client
// has per_client jobs queued nothing of that client's is. 0 = no limit.
struct SubmitLimits {
  int max_queued = 0;
  int per_client = 0;
};

// Finished jobs kept: none that finished before finished_before (0 = no age limit), and only the
// newest keep_jobs finished ones (0 = no count limit). At most batch jobs go per call.
struct RetentionPolicy {
  double finished_before = 0;
  int keep_jobs = 0;
  int batch = 500;
};

// Derives a referring plan's JSON from its source plan's JSON and its transform_json. Throws on
// a transform it cannot apply.
using PlanResolver =
    std::function<std::string(const std::string& source_json, const std::string& transform_json)>;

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
  int64_t after_seq = 0;  // cursor: only jobs with seq > after_seq (seq < after_seq when
                          // newest_first; 0 = from the start either way)
  int limit = 50;
  bool newest_first = false;  // issue 15: the dashboard reads the newest page only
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
  int failed = 0;     // started max_attempts times already: finished as failed
};

// Which running jobs recovery may take back.
struct RecoverPolicy {
  // True when the lease's owner can no longer renew it (its process is gone). A lease of an
  // owner that may be alive is left until it expires. Empty = only expired leases.
  std::function<bool(const std::string& owner)> owner_gone;
  // A job orphaned after this many starts ends failed (attempts_exhausted); 0 = no cap.
  int max_attempts = 0;
};

class Store {
 public:
  // Opens (creating if needed), checks (PRAGMA quick_check) and migrates. busy_timeout_ms
  // applies to every connection. Throws StoreError: read_only, damaged, schema_newer, busy,
  // full, cannot_open.
  static std::unique_ptr<Store> open(const std::string& path, int busy_timeout_ms = 5000);
  // The whole-file PRAGMA integrity_check of the database at path, read-only (a daemon may be
  // using it): "ok", or the problems found, one a line. Throws StoreError.
  static std::string check_file(const std::string& path);
  // PRAGMA user_version of the file at path, read-only; -1 when it cannot be read.
  static int file_schema_version(const std::string& path);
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
  SubmitOutcome submit(JobRecord job, const SubmitLimits& limits,
                       const std::vector<PlanRecord>& plans = {},
                       const std::vector<SolutionRecord>& solutions = {});
  // What submit() would answer without inserting, read without the writer (so without waiting
  // for it): the replay, conflict, existing job or limit; nullopt when submit would insert.
  // submit() decides again inside its transaction.
  std::optional<SubmitOutcome> precheck(const JobRecord& job, const SubmitLimits& limits) const;

  // A request with idem_key answered with an error: records the key with body_hash (the first
  // answer of a key stands; a later one changes nothing).
  void record_idempotent_error(const std::string& idem_key, const std::string& body_hash,
                               int status, double now);

  // Takes the oldest queued job that is not a twin of a running one (same input_key): state
  // running, lease to owner until lease_expires, attempts+1, started_at = now.
  std::optional<JobRecord> lease_next(const std::string& owner, double now, double lease_expires);

  // Progress while running; also extends the lease. The counts and work_fraction never go down
  // (a smaller value than the stored one leaves it). False when the lease is no longer owner's.
  bool heartbeat(const std::string& id, const std::string& owner, double lease_expires,
                 const std::string& stage, uint64_t solutions_examined, uint64_t plans_found,
                 double work_fraction = -1);

  // Anytime results: a running job's plans so far, best first, replace the ones it published
  // before, in one transaction (readers see the old list or the new one); plans_found rises to
  // plans.size(). The caller keeps a plan's id while the plan stays in the list. False (nothing
  // written) when owner no longer holds the lease.
  bool publish(const std::string& id, const std::string& owner,
               const std::vector<PlanRecord>& plans);

  // Ends a running job (terminal state) with its plans (replacing those it published) and
  // solutions; solutions_examined and work_fraction never go below what heartbeats recorded
  // (advice and planning count separately). False (nothing written) when owner no longer holds
  // the lease.
  bool finish(const std::string& id, const std::string& owner, const std::string& state, double now,
              uint64_t solutions_examined, uint64_t plans_found, const std::string& error_json,
              const std::vector<PlanRecord>& plans, const std::vector<SolutionRecord>& solutions,
              const std::string& source_job = "", const std::string& outcome_json = "",
              bool best_proven = false, double work_fraction = -1);

  // Gives a running job back to the queue (drain at shutdown); the plans it published go.
  bool requeue(const std::string& id, const std::string& owner);

  // Running jobs whose lease expired before now go back to queued (or end failed after
  // max_attempts starts; 0 = no cap).
  RecoverCounts requeue_expired(double now, int max_attempts = 0);

  // Start-up: running jobs whose lease expired or whose owner is gone go back to queued,
  // cancelled if a cancel had been requested, failed after policy.max_attempts starts.
  RecoverCounts recover(double now, const RecoverPolicy& policy);

  // Queued: cancelled at once. Running: cancel_requested set (the worker stops it). Terminal:
  // finished (nothing changes).
  CancelOutcome cancel(const std::string& id, double now);

  // Deletes finished jobs outside the policy (see RetentionPolicy), oldest first, with their
  // plans and solutions. Returns how many jobs were deleted.
  int prune(const RetentionPolicy& policy);

  // Installed once, before any read: how reads derive a referring plan (source_plan set).
  // Without one, such a plan reads with an empty plan_json.
  void set_plan_resolver(PlanResolver resolver);

  // --- reads (concurrent) ---
  std::optional<JobRecord> job(const std::string& id) const;
  std::vector<JobRecord> jobs(const JobFilter& filter) const;
  // The newest succeeded job with this input_key (the cache), if any.
  std::optional<JobRecord> succeeded_by_input_key(const std::string& input_key) const;
  // The newest job with this input_key that ended no_plan after a complete run (no source_job).
  std::optional<JobRecord> no_plan_by_input_key(const std::string& input_key) const;
  bool cancel_requested(const std::string& id) const;
  std::optional<IdempotencyRecord> idempotency(const std::string& idem_key) const;

  std::optional<PlanRecord> plan(const std::string& id) const;
  // derive = false: referring plans come back with plan_json "" (when only ids are wanted).
  std::vector<PlanRecord> plans_of_job(const std::string& job_id, bool derive = true) const;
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
  // Jobs that finished at or after since and before until, oldest finish first (issue 15: the
  // daemon's throughput and latency over a window, from the store, so a restart loses none).
  std::vector<JobTimes> finished_between(double since, double until) const;
  // "ok" when PRAGMA integrity_check says so, else its first message.
  std::string integrity_check() const;
  // False while writes fail for want of space: after a write failed with StoreFault::full and
  // until a small probe write succeeds (tried here, at most once a second).
  bool writable();

 private:
  struct Impl;
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace somaplan::storage
