// Child processes for the tests: the real binaries, with their output captured, each waited for
// with a deadline (a hang fails the test instead of stalling the suite). This is the one way the
// tests start a process; every test folder has tests/support on its include path.
//
//   Child c({bin("somaplan"), "solve", "--shape", "cube"}, {.out = Output::pipe});
//   c.line_starting("11520", 5s);
//   Result r = run({bin("somaplan"), "check", path}, scratch);   // waits, reads stdout/stderr
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace somaplan::testing {

inline std::string bin(const std::string& name) {
  return std::string(SOMAPLAN_BIN_DIR) + "/" + name;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A unique scratch path prefix (no file is made): the Child writes <scratch>.out and .err.
inline std::string scratch_path(const std::string& name) {
  static int serial = 0;
  return (std::filesystem::temp_directory_path() /
          (name + "." + std::to_string(::getpid()) + "." + std::to_string(++serial)))
      .string();
}

// "plan --shape cube --json" -> {"plan", "--shape", "cube", "--json"} (no quoting: test
// arguments never hold spaces).
inline std::vector<std::string> split_words(const std::string& words) {
  std::vector<std::string> out;
  std::istringstream in(words);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// bin(name) followed by the words of args.
inline std::vector<std::string> command(const std::string& name, const std::string& args) {
  std::vector<std::string> argv = {bin(name)};
  for (auto& w : split_words(args)) argv.push_back(std::move(w));
  return argv;
}

struct Result {
  int status = -1;  // exit status, 128 + signal when killed by one, -1 when killed at the deadline
  std::string out, err;
};

// Where a child's standard output goes.
enum class Output {
  file,    // <scratch>.out, read into Result::out
  pipe,    // readable while it runs (line_starting); Result::out stays empty
  append,  // appended to `log` together with stderr (a daemon's log across restarts)
};

struct SpawnOptions {
  Output out = Output::file;
  std::string log;            // Output::append: the file stdout and stderr go to
  int stderr_fd = -1;         // >= 0: stderr goes to this descriptor (e.g. a pty) instead of a file
  bool merge_stderr = false;  // Output::file: stderr into <scratch>.out as well (like 2>&1)
};

inline int exit_status(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return -1;
}

class Child {
 public:
  Child(std::vector<std::string> argv, const std::string& scratch, const SpawnOptions& options = {})
      : scratch_(scratch), options_(options) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    int write_end = -1;
    const std::string out_path = scratch + ".out", err_path = scratch + ".err";
    switch (options.out) {
      case Output::pipe: {
        int p[2];
        if (::pipe(p) != 0) throw std::runtime_error("pipe");
        out_fd_ = p[0];
        write_end = p[1];
        posix_spawn_file_actions_adddup2(&actions, p[1], 1);
        posix_spawn_file_actions_addclose(&actions, p[0]);
        posix_spawn_file_actions_addclose(&actions, p[1]);
        break;
      }
      case Output::file:
        posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(),
                                         O_WRONLY | O_CREAT | O_TRUNC, 0644);
        break;
      case Output::append:
        posix_spawn_file_actions_addopen(&actions, 1, options.log.c_str(),
                                         O_WRONLY | O_CREAT | O_APPEND, 0644);
        break;
    }
    if (options.stderr_fd >= 0)
      posix_spawn_file_actions_adddup2(&actions, options.stderr_fd, 2);
    else if (options.out == Output::append || (options.out == Output::file && options.merge_stderr))
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
    else
      posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (write_end >= 0) ::close(write_end);
    if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
  }
  // Backwards form: stdout to a pipe when out_pipe, else to <scratch>.out.
  Child(std::vector<std::string> argv, const std::string& scratch, bool out_pipe)
      : Child(std::move(argv), scratch, out_pipe ? piped() : SpawnOptions{}) {}
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      wait_for(std::chrono::seconds(5));
    }
    if (out_fd_ >= 0) ::close(out_fd_);
  }

  pid_t pid() const { return pid_; }

  static SpawnOptions piped() {
    SpawnOptions o;
    o.out = Output::pipe;
    return o;
  }

  // False once it has exited (and then it is reaped; exit_status() says how).
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      status_ = exit_status(status);
      return false;
    }
    return true;
  }
  int exit_status_or(int fallback) const { return pid_ > 0 ? fallback : status_; }

  void signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
  }

  // SIGKILL and reap at once (a crash, as the daemon tests make one).
  void kill_hard() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    status_ = exit_status(status);
    pid_ = -1;
  }

  // The next stdout line starting with prefix (the rest of it), within timeout; "" if none.
  // Output::pipe only.
  std::string line_starting(const std::string& prefix, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      size_t nl;
      while ((nl = buffer_.find('\n')) != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
      }
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return "";
      pollfd p{out_fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return "";
      char buf[512];
      ssize_t n = ::read(out_fd_, buf, sizeof buf);
      if (n <= 0) return "";
      buffer_.append(buf, static_cast<size_t>(n));
    }
  }

  // Waits for the exit; kills at the deadline (then status -1). Reads the captured output.
  Result wait_for(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill_hard();
        status_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    Result r;
    r.status = status_;
    if (options_.out == Output::file) r.out = slurp(scratch_ + ".out");
    if (options_.out != Output::append && options_.stderr_fd < 0 && !options_.merge_stderr)
      r.err = slurp(scratch_ + ".err");
    return r;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  int out_fd_ = -1;
  std::string scratch_, buffer_;
  SpawnOptions options_;
};

// Runs argv to its end (or the deadline) with stdout and stderr captured.
inline Result run(std::vector<std::string> argv, const std::string& scratch,
                  std::chrono::milliseconds timeout = std::chrono::seconds(30),
                  const SpawnOptions& options = {}) {
  Child c(std::move(argv), scratch, options);
  return c.wait_for(timeout);
}

// The same with a scratch path of its own.
inline Result run(std::vector<std::string> argv,
                  std::chrono::milliseconds timeout = std::chrono::seconds(30),
                  const SpawnOptions& options = {}) {
  const std::string scratch = scratch_path("run");
  Result r = run(std::move(argv), scratch, timeout, options);
  std::error_code ec;
  std::filesystem::remove(scratch + ".out", ec);
  std::filesystem::remove(scratch + ".err", ec);
  return r;
}

}  // namespace somaplan::testing
