#include "somaplan/server/engine.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <random>

#include "somaplan/check/check.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/plan/plan_json.h"
#include "somaplan/assemble/plan_transform.h"
#include "somaplan/api/sha256.h"

namespace somaplan::server {

using api::job_keys;
using api::sha256_hex;
using api::spec_from_json;
using api::spec_to_json;

using nlohmann::json;
using storage::JobRecord;
using storage::PlanRecord;
using storage::SolutionRecord;

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

namespace {

// What the planner found out, kept with the job so that a job without a plan says why.
json outcome_json(const PlanResult& r) {
  json failures = json::object();
  for (int f = 0; f <= static_cast<int>(Failure::bored); ++f) {
    const uint64_t n = f < static_cast<int>(r.failures.size()) ? r.failures[f] : 0;
    if (n) failures[to_string(static_cast<Failure>(f))] = n;
  }
  return {{"solutions_examined", r.solutions_examined},
          {"solutions_bored", r.solutions_bored},
          {"failures", failures},
          {"plans_rejected", r.plans_rejected},
          {"wrist_refused", r.wrist_refused},
          // Placements whose orientation no regrasp reaches, dropped before solving: when this
          // removes every solution, solutions_examined is 0 and this is the reason.
          {"placements_unreachable", r.placements_removed},
          {"planning_s", r.seconds}};
}

const char* stage_name(int stage) {
  switch (stage) {
    case 0:
      return "solving";
    case 1:
      return "ordering";
    case 2:
      return "regrasping";
    case 3:
      return "padding";
    default:
      return "done";
  }
}

std::string error_json(const std::string& code, const std::string& message,
                       const json& details = json::object()) {
  return json{{"code", code}, {"message", message}, {"details", details}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

}  // namespace

std::vector<SolutionRecord> solutions_of_plans(const std::vector<Plan>& plans,
                                               const std::vector<std::string>& plan_ids,
                                               const std::string& job_id,
                                               const std::string& shape_hash) {
  std::vector<SolutionRecord> out;
  for (size_t i = 0; i < plans.size(); ++i) {
    const Plan& p = plans[i];
    const auto to_canonical = find_table_move(p.target.cells, canonical_table_form(p.target.cells));
    if (!to_canonical) continue;  // cannot happen: the canonical form is a move of the shape
    json parts = json::object();  // part name -> cells; std::map keeps names sorted
    for (const Step& s : p.steps)
      parts[s.part] = cells_to_json(move_cells(s.final_cells, *to_canonical));
    SolutionRecord r;
    r.shape_hash = shape_hash;
    r.job_id = job_id;
    r.plan_id = plan_ids[i];
    r.cells_json = parts.dump();
    r.key = sha256_hex(r.cells_json);
    out.push_back(std::move(r));
  }
  return out;
}

Engine::Engine(storage::Store& store, EngineConfig config)
    : store_(store), config_(std::move(config)) {
  std::random_device rd;
  id_state_ = (uint64_t(rd()) << 32) ^ rd() ^ uint64_t(unix_now() * 1e6);
}

Engine::~Engine() {
  if (!workers_.empty() || monitor_.joinable()) drain(0);
}

std::string Engine::new_id(const char* prefix) {
  uint64_t x;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id_state_ += 0x9e3779b97f4a7c15ull;  // splitmix64
    x = id_state_;
  }
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  char buf[24];
  std::snprintf(buf, sizeof buf, "%s%016llx", prefix, static_cast<unsigned long long>(x));
  return buf;
}

void Engine::start() {
  const auto rec = store_.recover(unix_now());
  if (rec.requeued || rec.cancelled)
    spdlog::info("recovered orphaned jobs: {} requeued, {} cancelled", rec.requeued, rec.cancelled);
  stopping_ = false;
  accepting_ = true;
  for (int i = 0; i < config_.workers; ++i) {
    ++threads_alive_;
    workers_.emplace_back([this, i] { worker_loop(i); });
  }
  monitor_ = std::thread([this] { monitor_loop(); });
  spdlog::info("engine started: {} workers, queue limit {}", config_.workers, config_.max_queued);
}

void Engine::drain(double grace_s) {
  accepting_ = false;
  stopping_ = true;
  wake_.notify_all();
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (running_jobs() > 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    grace_over_ = true;  // a job registered from now on is stopped at once (run_job)
    for (auto& [id, r] : running_) {
      spdlog::info("job={} grace period over: stopping it to requeue", id);
      r->requeue = true;
      r->control.cancel = true;
    }
  }
  for (auto& t : workers_) t.join();
  workers_.clear();
  if (monitor_.joinable()) monitor_.join();
  spdlog::info("engine stopped");
}

void Engine::wake_workers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++wake_count_;
  }
  wake_.notify_all();
}

int Engine::running_jobs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(running_.size());
}

bool Engine::answer_from_cache(const JobSpec& spec, const JobKeys& keys, const std::string& job_id,
                               std::vector<PlanRecord>& plans,
                               std::vector<SolutionRecord>& solutions, std::string& source_job) {
  const auto source = store_.succeeded_by_input_key(keys.input_key);
  if (!source) return false;
  const JobSpec source_spec = spec_from_json(json::parse(source->request_json));
  const auto move = find_table_move(source_spec.shape.cells, spec.shape.cells);
  if (!move) return false;
  std::vector<Plan> moved;
  std::vector<std::string> ids;
  const double now = unix_now();
  for (const PlanRecord& rec : store_.plans_of_job(source->id)) {
    auto plan = move_plan(plan_from_json(json::parse(rec.plan_json)), *move);
    if (!plan) return false;
    plan->target.name = spec.shape.name;
    if (auto violation = check_plan(*plan)) {
      ++counters_.cache_rejects;
      spdlog::warn("job={} moved plan from job={} fails check_plan: planning instead", job_id,
                   source->id);
      return false;
    }
    PlanRecord out;
    out.id = new_id("p_");
    out.job_id = job_id;
    out.shape_hash = keys.shape_hash;
    out.rank = rec.rank;
    out.plan_json = plan_to_json(*plan).dump();
    out.created_at = now;
    ids.push_back(out.id);
    plans.push_back(std::move(out));
    moved.push_back(std::move(*plan));
  }
  if (plans.empty()) return false;
  solutions = solutions_of_plans(moved, ids, job_id, keys.shape_hash);
  source_job = source->id;
  return true;
}

SubmitResult Engine::submit(const JobSpec& spec, const std::string& idem_key,
                            const std::string& body_hash) {
  SubmitResult result;
  if (!accepting_) {
    result.status = SubmitStatus::draining;
    return result;
  }
  const JobKeys keys = job_keys(spec);
  JobRecord job;
  job.id = new_id("j_");
  job.request_json = spec_to_json(spec).dump();
  job.input_key = keys.input_key;
  job.exact_key = keys.exact_key;
  job.shape_hash = keys.shape_hash;
  job.idem_key = idem_key;
  job.idem_body = idem_key.empty() ? "" : body_hash;
  job.created_at = unix_now();

  std::vector<PlanRecord> plans;
  std::vector<SolutionRecord> solutions;
  std::string source;
  if (answer_from_cache(spec, keys, job.id, plans, solutions, source)) {
    job.state = storage::kSucceeded;
    job.started_at = job.finished_at = unix_now();
    job.stage = "done";
    job.plans_found = plans.size();
    job.source_job = source;
  }
  const auto out = store_.submit(job, config_.max_queued, plans, solutions);
  result.job = out.job;
  switch (out.kind) {
    case storage::SubmitKind::created:
      ++counters_.submitted;
      if (!source.empty()) {
        ++counters_.cache_hits;
        result.status = SubmitStatus::cached;
        spdlog::info("job={} answered from cache (plans of job={})", job.id, source);
      } else {
        result.status = SubmitStatus::created;
        spdlog::info("job={} queued shape={} cells={}", job.id, keys.shape_hash.substr(0, 12),
                     spec.shape.cells.size());
        wake_workers();
      }
      break;
    case storage::SubmitKind::existing:
      ++counters_.dedup_hits;
      result.status = SubmitStatus::existing;
      spdlog::info("job={} identical request resubmitted: returning it", out.job.id);
      break;
    case storage::SubmitKind::idempotent_replay:
      result.status = SubmitStatus::idempotent_replay;
      break;
    case storage::SubmitKind::idempotent_conflict:
      result.status = SubmitStatus::idempotent_conflict;
      break;
    case storage::SubmitKind::queue_full:
      result.status = SubmitStatus::queue_full;
      break;
  }
  return result;
}

storage::CancelOutcome Engine::cancel(const std::string& id) {
  auto out = store_.cancel(id, unix_now());
  if (out.kind == storage::CancelKind::requested) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = running_.find(id); it != running_.end()) it->second->control.cancel = true;
  }
  if (out.kind == storage::CancelKind::cancelled || out.kind == storage::CancelKind::requested)
    spdlog::info("job={} cancel {}", id,
                 out.kind == storage::CancelKind::cancelled ? "done (was queued)" : "requested");
  return out;
}

void Engine::worker_loop(int index) {
  const std::string owner = config_.worker_name + "/" + std::to_string(index);
  while (!stopping_) {
    // Read the wake-up count before looking at the queue: a job submitted after the look
    // changes it, so the wait below cannot miss it.
    uint64_t seen;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      seen = wake_count_;
    }
    std::optional<JobRecord> job;
    try {
      job = store_.lease_next(owner, unix_now(), unix_now() + config_.lease_s);
    } catch (const std::exception& e) {
      spdlog::error("{}: cannot lease a job: {}", owner, e.what());
    }
    if (!job) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(500),
                     [&] { return stopping_.load() || wake_count_ != seen; });
      continue;
    }
    run_job(*job, owner);
  }
  --threads_alive_;
}

void Engine::run_job(const JobRecord& job, const std::string& owner) {
  const double started = unix_now();
  spdlog::info("job={} started by {} (attempt {})", job.id, owner, job.attempts);
  auto running = std::make_shared<Running>();
  running->owner = owner;
  auto finish = [&](const std::string& state, const std::string& error,
                    const std::vector<PlanRecord>& plans, const std::vector<SolutionRecord>& sols,
                    const std::string& source = "", const std::string& outcome = "") {
    const uint64_t examined = running->control.solutions_examined.load();
    bool ok = false;
    try {
      ok = store_.finish(job.id, owner, state, unix_now(), examined, plans.size(), error, plans,
                         sols, source, outcome);
    } catch (const std::exception& e) {
      spdlog::error("job={} cannot record its end: {}", job.id, e.what());
    }
    if (ok)
      spdlog::info("job={} {} in {:.3f} s: {} plans, {} solutions examined", job.id, state,
                   unix_now() - started, plans.size(), examined);
    else
      spdlog::warn("job={} lease lost before it finished; another worker owns it", job.id);
  };

  JobSpec spec;
  try {
    spec = spec_from_json(json::parse(job.request_json));
  } catch (const std::exception& e) {
    ++counters_.failures;
    finish(storage::kFailed, error_json("bad_stored_request", e.what()), {}, {});
    return;
  }
  if (job.cancel_requested) {
    finish(storage::kCancelled, "", {}, {});
    return;
  }
  // Another job may have solved the same shape since this one was queued.
  {
    std::vector<PlanRecord> plans;
    std::vector<SolutionRecord> sols;
    std::string source;
    bool cached = false;
    try {
      cached = answer_from_cache(spec, job_keys(spec), job.id, plans, sols, source);
    } catch (const std::exception& e) {
      spdlog::warn("job={} cache lookup failed: {}", job.id, e.what());
    }
    if (cached) {
      ++counters_.cache_hits;
      spdlog::info("job={} answered from cache (plans of job={})", job.id, source);
      finish(storage::kSucceeded, "", plans, sols, source);
      return;
    }
  }

  if (spec.robot.job_deadline_s > 0) running->deadline = started + spec.robot.job_deadline_s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_[job.id] = running;
    if (grace_over_) {
      running->requeue = true;
      running->control.cancel = true;
    }
  }
  ++counters_.planner_runs;
  PlanResult result;
  std::string failure;
  try {
    result = plan_assembly(spec.shape, spec.parts, spec.layout, spec.robot, spec.options,
                           &running->control);
  } catch (const InputError& e) {
    failure = error_json(e.code(), e.what(), json{{"where", e.where()}});
  } catch (const std::exception& e) {
    failure = error_json("internal", e.what());
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_.erase(job.id);
  }
  counters_.solutions_examined += result.solutions_examined;
  counters_.plans_found += result.plans.size();

  if (!failure.empty()) {
    ++counters_.failures;
    spdlog::warn("job={} failed: {}", job.id, failure);
    finish(storage::kFailed, failure, {}, {});
    return;
  }
  if (result.status == PlanStatus::cancelled && running->requeue) {
    ++counters_.requeued;
    if (store_.requeue(job.id, owner)) spdlog::info("job={} requeued (drain)", job.id);
    return;
  }
  std::string state;
  switch (result.status) {
    case PlanStatus::succeeded:
      state = storage::kSucceeded;
      break;
    case PlanStatus::no_plan:
      state = storage::kNoPlan;
      break;
    case PlanStatus::bored:
      state = storage::kBored;
      break;
    case PlanStatus::cancelled:
      state = running->timed_out ? storage::kBored : storage::kCancelled;
      break;
  }
  std::vector<PlanRecord> plans;
  std::vector<std::string> ids;
  const JobKeys keys = job_keys(spec);
  for (size_t i = 0; i < result.plans.size(); ++i) {
    PlanRecord p;
    p.id = new_id("p_");
    p.job_id = job.id;
    p.shape_hash = keys.shape_hash;
    p.rank = static_cast<int>(i);
    p.plan_json = plan_to_json(result.plans[i]).dump();
    p.created_at = unix_now();
    ids.push_back(p.id);
    plans.push_back(std::move(p));
  }
  // The state says how the run ended, whatever it found (docs/api.md "Job states"): a job
  // stopped by its deadline is bored and a cancelled one cancelled, each keeping and listing
  // the plans found before it stopped.
  const std::string error =
      running->timed_out && plans.empty()
          ? error_json("deadline", "the job's deadline (robot.job_deadline_s) passed")
          : "";
  finish(state, error, plans, solutions_of_plans(result.plans, ids, job.id, keys.shape_hash), "",
         outcome_json(result).dump());
}

void Engine::monitor_loop() {
  double last_reap = 0;
  while (threads_alive_ > 0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(config_.heartbeat_s));
    std::vector<std::pair<std::string, std::shared_ptr<Running>>> running;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      running.assign(running_.begin(), running_.end());
    }
    const double now = unix_now();
    for (auto& [id, r] : running) {
      try {
        const bool held = store_.heartbeat(
            id, r->owner, now + config_.lease_s, stage_name(r->control.stage.load()),
            r->control.solutions_examined.load(), r->control.plans_found.load());
        if (!held) r->control.cancel = true;  // someone else owns it now: stop wasting work
        if (store_.cancel_requested(id)) r->control.cancel = true;
      } catch (const std::exception& e) {
        spdlog::warn("job={} heartbeat failed: {}", id, e.what());
      }
      if (r->deadline > 0 && now > r->deadline && !r->timed_out) {
        spdlog::info("job={} deadline passed: stopping it", id);
        r->timed_out = true;
        r->control.cancel = true;
      }
    }
    if (now - last_reap > config_.lease_s / 2) {
      last_reap = now;
      try {
        if (int n = store_.requeue_expired(now); n > 0) {
          counters_.requeued += n;
          spdlog::info("{} jobs with expired leases requeued", n);
          wake_workers();
        }
      } catch (const std::exception& e) {
        spdlog::warn("lease reaper failed: {}", e.what());
      }
    }
  }
}

}  // namespace somaplan::server
