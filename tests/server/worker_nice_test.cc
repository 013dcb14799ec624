// The planning threads yield to the daemon's I/O threads by a nice increment relative to the
// daemon's own nice value (server/src/engine.cc): a daemon started under `nice -n 5` (or a
// systemd unit's Nice=) plans at 15, not at an absolute 10 that would rank its planners above
// its own HTTP threads whenever the daemon runs nicer than 10.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "support.h"

namespace somaplan::test {
namespace {

// The nice values of this process's threads (/proc/self/task/*/stat, field 19).
std::multiset<int> thread_nice_values() {
  std::multiset<int> out;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t comm_end = stat.rfind(')');  // the name may hold spaces
    if (comm_end == std::string::npos) continue;
    std::istringstream fields(stat.substr(comm_end + 2));
    std::string field;
    // After the name: state is field 3, nice is field 19.
    for (int i = 3; i < 19 && fields >> field; ++i) {
    }
    int nice = 0;
    if (fields >> nice) out.insert(nice);
  }
  return out;
}

TEST(WorkerNice, PlanningThreadsAreNicerThanTheDaemonByAnIncrement) {
  // Threads inherit the nice value of the thread that creates them: every thread of the
  // server below starts at this thread's.
  ASSERT_EQ(setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 5), 0);
  TestServer s;
  auto job = post_json(s.port, "/v1/jobs", {{"figure", "bedlam"}});
  ASSERT_EQ(job.status, 202) << job.body;
  const std::string id = job.body_json()["id"];
  ASSERT_TRUE(wait_until(
      [&] { return http(s.port, "GET", "/v1/jobs/" + id).body_json()["state"] == "running"; }, 30));
  // Every worker lowers its own priority when it starts (the idle one as well).
  std::multiset<int> nice;
  ASSERT_TRUE(wait_until(
      [&] {
        nice = thread_nice_values();
        return nice.count(15) >= 2;
      },
      10))
      << "no planning thread at 5 + 10; highest nice " << *nice.rbegin();
  EXPECT_EQ(nice.count(10), 0u) << "a thread at an absolute 10";
  EXPECT_EQ(http(s.port, "DELETE", "/v1/jobs/" + id).status, 202);  // cancel requested
  // Back to 0 for the cases after this one in the same process (allowed as root; else it stays).
  setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 0);
}

}  // namespace
}  // namespace somaplan::test
