// A progress line on stderr for long commands (somaplan solve, somaplan census): redrawn a few
// times a second while the command runs, erased when it ends. Only when stderr is a terminal;
// otherwise nothing at all is written, so scripts and pipes see exactly what they saw before.
#pragma once

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace somaplan::cli {

class ProgressLine {
 public:
  // text(seconds since start) is called on the progress thread: it must only read atomics.
  // enabled false (e.g. results are streaming to the same terminal): nothing is drawn.
  ProgressLine(bool enabled, std::function<std::string(double)> text) : text_(std::move(text)) {
    if (!enabled || !isatty(STDERR_FILENO)) return;
    thread_ = std::thread([this] { run(); });
  }
  ~ProgressLine() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_one();
    thread_.join();
    std::fputs("\r\033[K", stderr);  // erase the line: the result follows on clean lines
    std::fflush(stderr);
  }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Human-readable counts: 1234 -> "1234", 12345678 -> "12.3M".
  static std::string si(double v) {
    char buf[32];
    if (v >= 1e9) {
      std::snprintf(buf, sizeof buf, "%.2fG", v / 1e9);
    } else if (v >= 1e6) {
      std::snprintf(buf, sizeof buf, "%.1fM", v / 1e6);
    } else if (v >= 1e4) {
      std::snprintf(buf, sizeof buf, "%.1fk", v / 1e3);
    } else {
      std::snprintf(buf, sizeof buf, "%.0f", v);
    }
    return buf;
  }

 private:
  void run() {
    const auto start = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(mutex_);
    // The first line after a short delay, so that quick commands print none.
    while (!wake_.wait_for(lock, std::chrono::milliseconds(250), [this] { return done_; })) {
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "\r\033[K%s", text_(s).c_str());
      std::fflush(stderr);
    }
  }

  std::function<std::string(double)> text_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace somaplan::cli
