// setProcessThreadsFifo (~realtime_priority of the processing nodes): every thread of the process,
// those running already and those started afterwards, to SCHED_FIFO and back; refused without the
// privilege (then nothing changes).
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "rtmsk/ros/realtime_priority.h"

namespace {

using rtmsk::ros_layer::setProcessThreadsFifo;

// The policy and priority the kernel holds for thread `tid` (pthread_getschedparam would return
// glibc's cached values, which a change through sched_setscheduler does not update).
std::pair<int, int> policyOf(pid_t tid) {
  sched_param sp{};
  EXPECT_EQ(sched_getparam(tid, &sp), 0);
  return {sched_getscheduler(tid), sp.sched_priority};
}

// A thread that blocks until released (a node's spinner or worker waiting for input).
struct Sleeper {
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  pid_t tid = 0;  // its kernel thread id
  std::thread t{[this] {
    std::unique_lock<std::mutex> lock(m);
    tid = static_cast<pid_t>(syscall(SYS_gettid));
    cv.notify_all();
    cv.wait(lock, [this] { return done; });
  }};
  Sleeper() {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [this] { return tid != 0; });
  }
  ~Sleeper() {
    {
      std::lock_guard<std::mutex> lock(m);
      done = true;
    }
    cv.notify_all();
    t.join();
  }
};

TEST(RealtimePriority, EveryThreadToFifoAndBack) {
  Sleeper before;
  ASSERT_EQ(sched_getscheduler(0), SCHED_OTHER);
  const auto r = setProcessThreadsFifo(3);
  if (r.refused > 0) {  // no CAP_SYS_NICE here: refused, and nothing changed
    EXPECT_EQ(r.error, EPERM);
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
    return;
  }
  EXPECT_GE(r.moved, 2);  // this thread and the sleeper (at least)
  EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
  EXPECT_EQ(policyOf(before.tid), std::make_pair(SCHED_FIFO, 3));
  {
    Sleeper after;  // started later: inherits the policy (PTHREAD_INHERIT_SCHED)
    EXPECT_EQ(policyOf(after.tid), std::make_pair(SCHED_FIFO, 3));
  }
  const auto back = setProcessThreadsFifo(0);
  EXPECT_EQ(back.refused, 0);
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
  EXPECT_EQ(policyOf(before.tid), std::make_pair(SCHED_OTHER, 0));
}

TEST(RealtimePriority, PriorityOutsideTheRangeThrows) {
  EXPECT_THROW(setProcessThreadsFifo(100), std::invalid_argument);
  EXPECT_THROW(setProcessThreadsFifo(-1), std::invalid_argument);
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
