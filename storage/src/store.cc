#include "somaplan/storage/store.h"

#include <sqlite3.h>

#include <algorithm>
#include <condition_variable>
#include <mutex>

#include "schema.h"

namespace somaplan::storage {

bool is_terminal_state(const std::string& s) {
  return s == kSucceeded || s == kNoPlan || s == kBored || s == kFailed || s == kCancelled;
}
bool is_known_state(const std::string& s) {
  return s == kQueued || s == kRunning || is_terminal_state(s);
}

namespace {

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw StoreError(what + ": " + sqlite3_errmsg(db));
}

// A prepared statement with positional binding from 1 and RAII finalisation.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK) fail(db, sql);
  }
  ~Stmt() { sqlite3_finalize(st_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(const std::string& v) {
    sqlite3_bind_text(st_, ++n_, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind(const char* v) { return bind(std::string(v)); }
  Stmt& bind_null_if_empty(const std::string& v) {
    if (v.empty()) {
      sqlite3_bind_null(st_, ++n_);
      return *this;
    }
    return bind(v);
  }
  Stmt& bind(double v) {
    sqlite3_bind_double(st_, ++n_, v);
    return *this;
  }
  Stmt& bind(int64_t v) {
    sqlite3_bind_int64(st_, ++n_, v);
    return *this;
  }
  Stmt& bind(int v) { return bind(static_cast<int64_t>(v)); }
  Stmt& bind(uint64_t v) { return bind(static_cast<int64_t>(v)); }

  // True while there is a row.
  bool step() {
    const int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(db_, "step");
  }
  void run() {
    while (step()) {
    }
  }

  std::string text(int i) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st_, i));
    return p ? std::string(p, sqlite3_column_bytes(st_, i)) : std::string();
  }
  double real(int i) const { return sqlite3_column_double(st_, i); }
  int64_t integer(int i) const { return sqlite3_column_int64(st_, i); }

 private:
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
  int n_ = 0;
};

void exec(sqlite3* db, const char* sql) {
  if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK) fail(db, sql);
}

sqlite3* open_connection(const std::string& path, int flags, int busy_timeout_ms) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    std::string message = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw StoreError("cannot open " + path + ": " + message);
  }
  sqlite3_busy_timeout(db, busy_timeout_ms);
  return db;
}

// The write transaction: BEGIN IMMEDIATE takes the write lock up front, so a transaction that
// reads then writes cannot fail half-way with SQLITE_BUSY.
class WriteTxn {
 public:
  explicit WriteTxn(sqlite3* db) : db_(db) { exec(db, "BEGIN IMMEDIATE"); }
  ~WriteTxn() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

constexpr const char* kJobColumns =
    "seq, id, state, request_json, input_key, exact_key, shape_hash, idem_key, idem_body, "
    "created_at, started_at, finished_at, lease_owner, lease_expires, stage, "
    "solutions_examined, plans_found, attempts, cancel_requested, error_json, source_job, "
    "outcome_json";

JobRecord read_job(const Stmt& s) {
  JobRecord j;
  j.seq = s.integer(0);
  j.id = s.text(1);
  j.state = s.text(2);
  j.request_json = s.text(3);
  j.input_key = s.text(4);
  j.exact_key = s.text(5);
  j.shape_hash = s.text(6);
  j.idem_key = s.text(7);
  j.idem_body = s.text(8);
  j.created_at = s.real(9);
  j.started_at = s.real(10);
  j.finished_at = s.real(11);
  j.lease_owner = s.text(12);
  j.lease_expires = s.real(13);
  j.stage = s.text(14);
  j.solutions_examined = static_cast<uint64_t>(s.integer(15));
  j.plans_found = static_cast<uint64_t>(s.integer(16));
  j.attempts = static_cast<int>(s.integer(17));
  j.cancel_requested = s.integer(18) != 0;
  j.error_json = s.text(19);
  j.source_job = s.text(20);
  j.outcome_json = s.text(21);
  return j;
}

constexpr const char* kPlanColumns = "seq, id, job_id, shape_hash, rank, plan_json, created_at";

PlanRecord read_plan(const Stmt& s) {
  PlanRecord p;
  p.seq = s.integer(0);
  p.id = s.text(1);
  p.job_id = s.text(2);
  p.shape_hash = s.text(3);
  p.rank = static_cast<int>(s.integer(4));
  p.plan_json = s.text(5);
  p.created_at = s.real(6);
  return p;
}

std::string sql(const char* head, const char* columns, const char* tail) {
  return std::string(head) + columns + tail;
}

std::optional<JobRecord> job_where_id(sqlite3* db, const std::string& id) {
  Stmt s(db, sql("SELECT ", kJobColumns, " FROM jobs WHERE id = ?").c_str());
  s.bind(id);
  if (!s.step()) return std::nullopt;
  return read_job(s);
}

void insert_plans(sqlite3* db, const std::vector<PlanRecord>& plans) {
  for (const PlanRecord& p : plans) {
    Stmt s(db,
           "INSERT INTO plans (id, job_id, shape_hash, rank, plan_json, created_at) "
           "VALUES (?, ?, ?, ?, ?, ?)");
    s.bind(p.id)
        .bind(p.job_id)
        .bind(p.shape_hash)
        .bind(p.rank)
        .bind(p.plan_json)
        .bind(p.created_at);
    s.run();
  }
}

void insert_solutions(sqlite3* db, const std::vector<SolutionRecord>& solutions) {
  for (const SolutionRecord& r : solutions) {
    // A solution already known for the shape (found by another job) is kept once.
    Stmt s(db,
           "INSERT OR IGNORE INTO solutions (shape_hash, job_id, plan_id, key, cells_json) "
           "VALUES (?, ?, ?, ?, ?)");
    s.bind(r.shape_hash).bind(r.job_id).bind(r.plan_id).bind(r.key).bind(r.cells_json);
    s.run();
  }
}

}  // namespace

// Read connections are opened on demand and returned to a free list; at most as many exist as
// threads have read at once.
struct Store::Impl {
  std::string path;
  int busy_timeout_ms = 5000;
  std::mutex write_mutex;
  sqlite3* writer = nullptr;
  std::mutex pool_mutex;
  std::vector<sqlite3*> free_readers;

  ~Impl() {
    for (sqlite3* db : free_readers) sqlite3_close(db);
    if (writer) sqlite3_close(writer);
  }

  class Reader {
   public:
    explicit Reader(Impl& impl) : impl_(impl) {
      {
        std::lock_guard<std::mutex> lock(impl.pool_mutex);
        if (!impl.free_readers.empty()) {
          db_ = impl.free_readers.back();
          impl.free_readers.pop_back();
        }
      }
      if (!db_) db_ = open_connection(impl.path, SQLITE_OPEN_READONLY, impl.busy_timeout_ms);
    }
    ~Reader() {
      std::lock_guard<std::mutex> lock(impl_.pool_mutex);
      impl_.free_readers.push_back(db_);
    }
    sqlite3* db() const { return db_; }

   private:
    Impl& impl_;
    sqlite3* db_ = nullptr;
  };
};

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::~Store() = default;

std::unique_ptr<Store> Store::open(const std::string& path, int busy_timeout_ms) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->busy_timeout_ms = busy_timeout_ms;
  impl->writer = open_connection(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, busy_timeout_ms);
  exec(impl->writer, "PRAGMA journal_mode = WAL");
  // NORMAL is durable across application crashes in WAL mode (only power loss can lose the
  // last transactions); FULL also survives power loss. Jobs are cheap to resubmit but a 202 is
  // a promise, so FULL.
  exec(impl->writer, "PRAGMA synchronous = FULL");
  exec(impl->writer, "PRAGMA foreign_keys = ON");
  migrate(impl->writer);
  return std::unique_ptr<Store>(new Store(std::move(impl)));
}

int Store::latest_schema_version() {
  return storage::latest_schema_version();
}

int Store::schema_version() const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), "PRAGMA user_version");
  return s.step() ? static_cast<int>(s.integer(0)) : 0;
}

SubmitOutcome Store::submit(JobRecord job, int max_queued, const std::vector<PlanRecord>& plans,
                            const std::vector<SolutionRecord>& solutions) {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  sqlite3* db = impl_->writer;
  WriteTxn txn(db);
  SubmitOutcome out;
  if (!job.idem_key.empty()) {
    Stmt s(db, "SELECT body_hash, job_id FROM idempotency_keys WHERE key = ?");
    s.bind(job.idem_key);
    if (s.step()) {
      const std::string body = s.text(0), id = s.text(1);
      if (!id.empty()) out.job = job_where_id(db, id).value_or(JobRecord{});
      out.kind = body == job.idem_body && !out.job.id.empty() ? SubmitKind::idempotent_replay
                                                              : SubmitKind::idempotent_conflict;
      return out;
    }
  }
  // Records the key with the job it is answered by (created or existing), in this transaction.
  auto record_key = [&](const std::string& job_id, const char* answer) {
    if (job.idem_key.empty()) return;
    Stmt s(db,
           "INSERT OR IGNORE INTO idempotency_keys (key, body_hash, job_id, answer, created_at) "
           "VALUES (?, ?, ?, ?, ?)");
    s.bind(job.idem_key).bind(job.idem_body).bind(job_id).bind(answer).bind(job.created_at);
    s.run();
  };
  {
    Stmt s(db, sql("SELECT ", kJobColumns,
                   " FROM jobs WHERE exact_key = ? AND state NOT IN ('failed', 'cancelled') "
                   "ORDER BY seq DESC LIMIT 1")
                   .c_str());
    s.bind(job.exact_key);
    if (s.step()) {
      out.job = read_job(s);
      out.kind = SubmitKind::existing;
    }
  }
  if (out.kind == SubmitKind::existing) {
    record_key(out.job.id, "existing");
    txn.commit();
    return out;
  }
  if (job.state == kQueued && max_queued > 0) {
    Stmt s(db, "SELECT COUNT(*) FROM jobs WHERE state = 'queued'");
    s.step();
    if (s.integer(0) >= max_queued) {
      out.kind = SubmitKind::queue_full;
      return out;
    }
  }
  {
    Stmt s(db,
           "INSERT INTO jobs (id, state, request_json, input_key, exact_key, shape_hash, idem_key, "
           "idem_body, created_at, started_at, finished_at, stage, solutions_examined, "
           "plans_found, error_json, source_job) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
           "?, ?)");
    s.bind(job.id).bind(job.state).bind(job.request_json).bind(job.input_key).bind(job.exact_key);
    s.bind(job.shape_hash).bind_null_if_empty(job.idem_key).bind_null_if_empty(job.idem_body);
    s.bind(job.created_at).bind(job.started_at).bind(job.finished_at).bind(job.stage);
    s.bind(job.solutions_examined).bind(job.plans_found).bind(job.error_json).bind(job.source_job);
    s.run();
  }
  insert_plans(db, plans);
  insert_solutions(db, solutions);
  record_key(job.id, job.state == kSucceeded ? "cached" : "created");
  out.job = *job_where_id(db, job.id);
  txn.commit();
  out.kind = SubmitKind::created;
  return out;
}

void Store::record_idempotent_error(const std::string& idem_key, const std::string& body_hash,
                                    int status, double now) {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  sqlite3* db = impl_->writer;
  WriteTxn txn(db);
  Stmt s(db,
         "INSERT OR IGNORE INTO idempotency_keys (key, body_hash, job_id, answer, created_at) "
         "VALUES (?, ?, '', ?, ?)");
  s.bind(idem_key).bind(body_hash).bind("error " + std::to_string(status)).bind(now);
  s.run();
  txn.commit();
}

std::optional<JobRecord> Store::lease_next(const std::string& owner, double now,
                                           double lease_expires) {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  sqlite3* db = impl_->writer;
  WriteTxn txn(db);
  std::string id;
  {
    Stmt s(db, "SELECT id FROM jobs WHERE state = 'queued' ORDER BY seq LIMIT 1");
    if (!s.step()) return std::nullopt;
    id = s.text(0);
  }
  {
    Stmt s(db,
           "UPDATE jobs SET state = 'running', lease_owner = ?, lease_expires = ?, started_at = ?, "
           "attempts = attempts + 1, stage = 'solving' WHERE id = ?");
    s.bind(owner).bind(lease_expires).bind(now).bind(id);
    s.run();
  }
  auto job = job_where_id(db, id);
  txn.commit();
  return job;
}

bool Store::heartbeat(const std::string& id, const std::string& owner, double lease_expires,
                      const std::string& stage, uint64_t solutions_examined, uint64_t plans_found) {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  sqlite3* db = impl_->writer;
  WriteTxn txn(db);
  Stmt s(db,
         "UPDATE jobs SET lease_expires = ?, stage = ?, solutions_examined = ?, plans_found = ? "
         "WHERE id = ? AND state = 'running' AND lease_owner = ?");
  s.bind(lease_expires).bind(stage).bind(solutions_examined).bind(plans_found).bind(id).bind(owner);
  s.run();
  const bool held = sqlite3_changes(db) == 1;
  txn.commit();
  return held;
}

bool Store::finish(const std::string& id, const std::string& owner, const std::string& state,
                   double now, uint64_t solutions_examined, uint64_t plans_found,
                   const std::string& error_json, const std::vector<PlanRecord>& plans,
                   const std::vector<SolutionRecord>& solutions, const std::string& source_job,
                   const std::string& outcome_json) {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  sqlite3* db = impl_->writer;
  WriteTxn txn(db);
  {
    Stmt s(
        db,
        "UPDATE jobs SET state = ?, finished_at = ?, solutions_examined = ?, plans_found = ?, "
        "error_json = ?, source_job = ?, outcome_json = ?, lease_owner = NULL, "
        "lease_expires = 0, stage = 'done' WHERE id = ? AND state = 'running' AND lease_owner = ?");
    s.bind(state).bind(now).bind(solutions_examined).bind(plans_found).bind(error_json);
    s.bind(source_job).bind(outcome_json).bind(id).bind(owner);
    s.run();
  }
  if (sqlite3_changes(db) != 1) return false;
  insert_plans(db, plans);
  insert_solutions(db, solutions);
  txn.commit();
  return true;
}

bool Store::requeue(const std::string& id, const std::string& owner) {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  sqlite3* db = impl_->writer;
  WriteTxn txn(db);
  Stmt s(db,
         "UPDATE jobs SET state = 'queued', lease_owner = NULL, lease_expires = 0, stage = '', "
         "started_at = 0 WHERE id = ? AND state = 'running' AND lease_owner = ?");
  s.bind(id).bind(owner);
  s.run();
  const bool held = sqlite3_changes(db) == 1;
  txn.commit();
  return held;
}

int Store::requeue_expired(double now) {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  sqlite3* db = impl_->writer;
  WriteTxn txn(db);
  Stmt s(db,
         "UPDATE jobs SET state = 'queued', lease_owner = NULL, lease_expires = 0, stage = '', "
         "started_at = 0 WHERE state = 'running' AND lease_expires < ?");
  s.bind(now);
  s.run();
  const int n = sqlite3_changes(db);
  txn.commit();
  return n;
}

RecoverCounts Store::recover(double now) {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  sqlite3* db = impl_->writer;
  WriteTxn txn(db);
  RecoverCounts counts;
  {
    Stmt s(db,
           "UPDATE jobs SET state = 'cancelled', finished_at = ?, lease_owner = NULL, "
           "lease_expires = 0, stage = 'done' WHERE state = 'running' AND cancel_requested = 1");
    s.bind(now);
    s.run();
    counts.cancelled = sqlite3_changes(db);
  }
  {
    Stmt s(db,
           "UPDATE jobs SET state = 'queued', lease_owner = NULL, lease_expires = 0, stage = '', "
           "started_at = 0 WHERE state = 'running'");
    s.run();
    counts.requeued = sqlite3_changes(db);
  }
  txn.commit();
  return counts;
}

CancelOutcome Store::cancel(const std::string& id, double now) {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  sqlite3* db = impl_->writer;
  WriteTxn txn(db);
  CancelOutcome out;
  auto job = job_where_id(db, id);
  if (!job) return out;
  if (job->state == kQueued) {
    Stmt s(db,
           "UPDATE jobs SET state = 'cancelled', cancel_requested = 1, finished_at = ?, "
           "stage = 'done' WHERE id = ?");
    s.bind(now).bind(id);
    s.run();
    out.kind = CancelKind::cancelled;
  } else if (job->state == kRunning) {
    Stmt s(db, "UPDATE jobs SET cancel_requested = 1 WHERE id = ?");
    s.bind(id);
    s.run();
    out.kind = CancelKind::requested;
  } else {
    out.kind = CancelKind::finished;
  }
  out.job = *job_where_id(db, id);
  txn.commit();
  return out;
}

std::optional<JobRecord> Store::job(const std::string& id) const {
  Impl::Reader r(*impl_);
  return job_where_id(r.db(), id);
}

std::vector<JobRecord> Store::jobs(const JobFilter& f) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), sql("SELECT ", kJobColumns,
                     " FROM jobs WHERE seq > ? AND (? = '' OR state = ?) ORDER BY seq LIMIT ?")
                     .c_str());
  s.bind(f.after_seq).bind(f.state).bind(f.state).bind(f.limit);
  std::vector<JobRecord> out;
  while (s.step()) out.push_back(read_job(s));
  return out;
}

std::optional<JobRecord> Store::succeeded_by_input_key(const std::string& input_key) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), sql("SELECT ", kJobColumns,
                     " FROM jobs WHERE input_key = ? AND state = 'succeeded' AND source_job = '' "
                     "ORDER BY seq DESC LIMIT 1")
                     .c_str());
  s.bind(input_key);
  if (!s.step()) return std::nullopt;
  return read_job(s);
}

bool Store::cancel_requested(const std::string& id) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), "SELECT cancel_requested FROM jobs WHERE id = ?");
  s.bind(id);
  return s.step() && s.integer(0) != 0;
}

std::optional<IdempotencyRecord> Store::idempotency(const std::string& idem_key) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(),
         "SELECT key, body_hash, job_id, answer, created_at FROM idempotency_keys WHERE key = ?");
  s.bind(idem_key);
  if (!s.step()) return std::nullopt;
  return IdempotencyRecord{s.text(0), s.text(1), s.text(2), s.text(3), s.real(4)};
}

std::optional<PlanRecord> Store::plan(const std::string& id) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), sql("SELECT ", kPlanColumns, " FROM plans WHERE id = ?").c_str());
  s.bind(id);
  if (!s.step()) return std::nullopt;
  return read_plan(s);
}

std::vector<PlanRecord> Store::plans_of_job(const std::string& job_id) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(),
         sql("SELECT ", kPlanColumns, " FROM plans WHERE job_id = ? ORDER BY rank").c_str());
  s.bind(job_id);
  std::vector<PlanRecord> out;
  while (s.step()) out.push_back(read_plan(s));
  return out;
}

std::vector<PlanRecord> Store::plans_of_shape(const std::string& shape_hash, int64_t after_seq,
                                              int limit) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), sql("SELECT ", kPlanColumns,
                     " FROM plans WHERE shape_hash = ? AND seq > ? ORDER BY seq LIMIT ?")
                     .c_str());
  s.bind(shape_hash).bind(after_seq).bind(limit);
  std::vector<PlanRecord> out;
  while (s.step()) out.push_back(read_plan(s));
  return out;
}

std::vector<SolutionRecord> Store::solutions_of_shape(const std::string& shape_hash,
                                                      int64_t after_seq, int limit) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(),
         "SELECT seq, shape_hash, job_id, plan_id, key, cells_json FROM solutions "
         "WHERE shape_hash = ? AND seq > ? ORDER BY seq LIMIT ?");
  s.bind(shape_hash).bind(after_seq).bind(limit);
  std::vector<SolutionRecord> out;
  while (s.step()) {
    SolutionRecord rec;
    rec.seq = s.integer(0);
    rec.shape_hash = s.text(1);
    rec.job_id = s.text(2);
    rec.plan_id = s.text(3);
    rec.key = s.text(4);
    rec.cells_json = s.text(5);
    out.push_back(std::move(rec));
  }
  return out;
}

std::vector<std::pair<std::string, int64_t>> Store::count_by_state() const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), "SELECT state, COUNT(*) FROM jobs GROUP BY state ORDER BY state");
  std::vector<std::pair<std::string, int64_t>> out;
  while (s.step()) out.emplace_back(s.text(0), s.integer(1));
  return out;
}

int64_t Store::count_in_state(const std::string& state) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), "SELECT COUNT(*) FROM jobs WHERE state = ?");
  s.bind(state);
  s.step();
  return s.integer(0);
}

int64_t Store::count_cache_answered() const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), "SELECT COUNT(*) FROM jobs WHERE source_job != ''");
  s.step();
  return s.integer(0);
}

std::vector<double> Store::recent_plan_seconds(int n) const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(),
         "SELECT finished_at - started_at FROM jobs WHERE started_at > 0 AND finished_at > 0 "
         "AND source_job = '' AND state IN ('succeeded', 'no_plan', 'bored') "
         "ORDER BY seq DESC LIMIT ?");
  s.bind(n);
  std::vector<double> out;
  while (s.step()) out.push_back(s.real(0));
  return out;
}

std::string Store::integrity_check() const {
  Impl::Reader r(*impl_);
  Stmt s(r.db(), "PRAGMA integrity_check");
  return s.step() ? s.text(0) : "no answer";
}

}  // namespace somaplan::storage
