// The job engine: accepts planning jobs, runs them on a pool of worker threads, answers moved
// copies of solved shapes from the cache. It knows nothing of HTTP.
//
// Contract:
// - submit() returns only after the job is committed to the store (or found there).
// - Planning runs only on the engine's worker threads, never on the caller's.
// - One monitor thread, every heartbeat_s: extends the leases of running jobs and records their
//   progress, applies cancels requested through the store, enforces each job's deadline, and
//   requeues jobs whose lease expired (another daemon's crash leaves them running).
// - drain(): no new jobs (submit answers draining), no new leases; running jobs get grace_s to
//   finish, then are stopped and requeued (not cancelled), so a restart runs them again.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "somaplan/api/job_spec.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/storage/store.h"

namespace somaplan::server {

using api::JobKeys;
using api::JobSpec;

struct EngineConfig {
  int workers = 2;        // planning threads
  int max_queued = 1000;  // queued jobs beyond this: submit answers queue_full
  double lease_s = 30;    // a running job's lease; renewed every heartbeat
  int max_attempts = 3;   // a job orphaned after this many starts ends failed, not requeued
  double heartbeat_s = 0.25;
  std::string worker_name = "worker";  // lease owner prefix (host:pid in the daemon)
};

// Counters since start-up (the store holds the durable ones).
struct EngineCounters {
  std::atomic<uint64_t> submitted{0};      // new jobs inserted
  std::atomic<uint64_t> dedup_hits{0};     // identical request: the existing job returned
  std::atomic<uint64_t> cache_hits{0};     // answered by moving a cached plan
  std::atomic<uint64_t> cache_rejects{0};  // a moved plan failed check_plan (then planned)
  std::atomic<uint64_t> planner_runs{0};
  std::atomic<uint64_t> solutions_examined{0};
  std::atomic<uint64_t> plans_found{0};
  std::atomic<uint64_t> failures{0};
  std::atomic<uint64_t> requeued{0};  // leases expired or drained
};

enum class SubmitStatus {
  created,              // queued; a worker will plan it
  cached,               // a new job, already succeeded from the cache
  existing,             // identical request: the existing job
  idempotent_replay,    // same Idempotency-Key and body: the job it made
  idempotent_conflict,  // same Idempotency-Key, different body
  queue_full,
  draining,
};

struct SubmitResult {
  SubmitStatus status = SubmitStatus::created;
  storage::JobRecord job;
};

class Engine {
 public:
  Engine(storage::Store& store, EngineConfig config);
  ~Engine();  // drain(0) if still running
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // Recovers orphaned running jobs (store.recover: expired leases, or leases whose owner's
  // process is gone - lease_owner.h) and starts the workers and the monitor. Throws
  // storage::StoreError, having started nothing.
  void start();
  // Stops taking jobs, waits up to grace_s for running ones, requeues the rest, joins threads.
  void drain(double grace_s);
  // True between start() and the beginning of drain().
  bool accepting() const { return accepting_.load(); }
  bool workers_running() const { return threads_alive_.load() > 0; }

  // idem_key "" = none; body_hash identifies the request body for the idempotency check.
  SubmitResult submit(const JobSpec& spec, const std::string& idem_key,
                      const std::string& body_hash);
  storage::CancelOutcome cancel(const std::string& id);

  storage::Store& store() { return store_; }
  const EngineCounters& counters() const { return counters_; }
  const EngineConfig& config() const { return config_; }
  int running_jobs() const;

 private:
  struct Running {
    PlanControl control;
    std::string owner;
    double deadline = 0;               // unix seconds; 0 = none
    std::atomic<bool> requeue{false};  // stopped by drain: give back, don't cancel
    std::atomic<bool> timed_out{false};
  };

  void worker_loop(int index);
  void monitor_loop();
  void run_job(const storage::JobRecord& job, const std::string& owner);
  // Plans moved from the newest succeeded job with the same input_key, each passing
  // check_plan; empty when there is no such job or a moved plan fails.
  bool answer_from_cache(const JobSpec& spec, const JobKeys& keys, const std::string& job_id,
                         std::vector<storage::PlanRecord>& plans,
                         std::vector<storage::SolutionRecord>& solutions, std::string& source_job);
  std::string new_id(const char* prefix);
  void wake_workers();  // a job may be waiting: workers look at the queue again

  storage::Store& store_;
  EngineConfig config_;
  EngineCounters counters_;
  std::atomic<bool> accepting_{false};
  std::atomic<bool> stopping_{false};  // workers take no new job
  std::atomic<int> threads_alive_{0};
  std::vector<std::thread> workers_;
  std::thread monitor_;
  mutable std::mutex mutex_;  // guards running_, id_state_, grace_over_, wake_count_
  std::condition_variable wake_;
  std::map<std::string, std::shared_ptr<Running>> running_;
  uint64_t id_state_ = 0;
  bool grace_over_ = false;  // drain's grace period has passed
  uint64_t wake_count_ = 0;  // bumped whenever a job may have become available
};

// Solutions of the plans (each plan's final cells per part), moved into the shape's canonical
// frame so that the same solution found from any moved copy has one key.
std::vector<storage::SolutionRecord> solutions_of_plans(const std::vector<Plan>& plans,
                                                        const std::vector<std::string>& plan_ids,
                                                        const std::string& job_id,
                                                        const std::string& shape_hash);

double unix_now();

}  // namespace somaplan::server
