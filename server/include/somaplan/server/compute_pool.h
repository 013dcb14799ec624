// A bounded compute pool: a fixed number of threads taking tasks from a queue of bounded length.
// For CPU work a caller must not do on its own thread (an HTTP handler moving and checking
// cached plans) and that must not grow without bound under a flood.
//
// Contract:
// - try_post() never blocks: it queues the task, or returns false when max_pending tasks
//   already wait (the caller decides what to do instead: queue the job, answer busy).
// - Tasks run in the order posted, each on one pool thread; a task that throws ends only itself
//   (the exception is logged and dropped: report results through the task's own channel).
// - The destructor runs the tasks already queued, then joins the threads.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace somaplan::server {

class ComputePool {
 public:
  ComputePool(int threads, size_t max_pending);
  ~ComputePool();
  ComputePool(const ComputePool&) = delete;
  ComputePool& operator=(const ComputePool&) = delete;

  bool try_post(std::function<void()> task);
  size_t pending() const;

 private:
  void run();

  const size_t max_pending_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace somaplan::server
