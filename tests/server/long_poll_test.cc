// Issue 12 item 6 (what was left): a long poll's re-looks (GET /v1/jobs/{id}?wait=S) read the
// store; that read must not run on an HTTP I/O thread, or a read that waits for a database lock
// stalls every connection of that thread, /healthz included. Real daemon binary with one I/O
// thread, real socket, real SQLite file.
//
// How a read is made to wait: another process holds POSIX write locks on the five WAL read-mark
// bytes of the database's -shm file (what a stuck reader holding every read slot looks like to
// SQLite). A reader then retries for up to about 10 s before giving up, as a connection
// waiting out a lock does.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "support.h"

namespace somaplan::test {
namespace {

// SQLite's wal-index lock bytes (wal.c): WALINDEX_LOCK_OFFSET 120, then WRITE, CKPT, RECOVER and
// the WAL_NREADER (5) read marks.
constexpr off_t kReadMarkBytes = 120 + 3;
constexpr off_t kReadMarks = 5;

// Holds every read mark of db's -shm file until released (closing the descriptor drops them).
class ReadSlotsHeld {
 public:
  explicit ReadSlotsHeld(const std::string& db) : fd_(::open((db + "-shm").c_str(), O_RDWR)) {}
  ~ReadSlotsHeld() { release(); }
  // Takes the locks, retrying while the daemon itself is in a read (its lock is brief).
  bool take(double timeout_s) {
    struct flock lk {};
    lk.l_type = F_WRLCK;
    lk.l_whence = SEEK_SET;
    lk.l_start = kReadMarkBytes;
    lk.l_len = kReadMarks;
    return fd_ >= 0 && wait_until([&] { return ::fcntl(fd_, F_SETLK, &lk) == 0; }, timeout_s);
  }
  void release() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

TEST(LongPoll, RelooksDoNotReadTheStoreOnTheIoThread) {
  TempDir dir;
  Daemon d(dir.file("data"), {"--io-threads", "1", "--workers", "1"});
  ASSERT_NE(d.port, 0);
  // A job that stays running while the poll waits on it.
  const auto posted =
      post_json(d.port, "/v1/jobs",
                {{"figure", "bedlam"}, {"options", {{"boredom", false}, {"best_k", 16}}}});
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::string id = posted.body_json()["id"];
  ASSERT_TRUE(wait_until(
      [&] { return http(d.port, "GET", "/v1/jobs/" + id).body_json()["state"] == "running"; }, 20));

  std::atomic<bool> poll_done{false};
  std::thread poller([&] {
    http(d.port, "GET", "/v1/jobs/" + id + "?wait=6");
    poll_done = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the listener is re-looking
  ReadSlotsHeld held(dir.file("data/somaplan.db"));
  ASSERT_TRUE(held.take(5)) << "could not lock the -shm read marks";
  std::this_thread::sleep_for(std::chrono::milliseconds(250));  // a re-look is now waiting
  const auto asked = std::chrono::steady_clock::now();
  const std::string health =
      raw_exchange(d.port, "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 1.5);
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  held.release();
  EXPECT_EQ(raw_status(health), 200) << "no /healthz answer in 1.5 s while a re-look waited";
  EXPECT_LT(waited_s, 1.0);
  http(d.port, "DELETE", "/v1/jobs/" + id);
  poller.join();
  EXPECT_TRUE(poll_done.load());
}

}  // namespace
}  // namespace somaplan::test
