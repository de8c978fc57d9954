#include "ui/jobs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/worker_gate.h"

namespace pushtamp::ui {
namespace {

// what the queue needs of a state: a log with Error()
struct FakeState {
  struct {
    std::vector<std::string> errors;
    void Error(const std::string& e) { errors.push_back(e); }
  } log;
  std::vector<std::string> applied;
};
using Queue = BasicJobQueue<FakeState>;
using Gate = pushtamp::testing_support::WorkerGate;

// applies finished jobs until `n` have been applied in all; fails after 30 s
void ApplyUntil(Queue& q, FakeState& s, int n) {
  const auto start = std::chrono::steady_clock::now();
  int applied = 0;
  while (applied < n) {
    applied += q.ApplyFinished(s);
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30)) << "jobs did not finish";
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

TEST(JobQueue, RunsJobsOffTheCallingThreadAndAppliesThemWhenAsked) {
  Queue q;
  FakeState s;
  const std::thread::id ui = std::this_thread::get_id();
  std::atomic<bool> elsewhere{false};
  ASSERT_TRUE(q.Submit("a", [&](const CancelFlag&) -> Queue::Apply {
    elsewhere = std::this_thread::get_id() != ui;
    return [](FakeState& st) { st.applied.push_back("a"); };
  }));
  EXPECT_TRUE(q.busy("a"));
  EXPECT_FALSE(q.idle());
  ApplyUntil(q, s, 1);
  EXPECT_TRUE(elsewhere);
  EXPECT_EQ(s.applied, std::vector<std::string>{"a"});
  EXPECT_TRUE(q.idle());
  EXPECT_FALSE(q.busy("a"));
}

// the hook tests hold a job with: on the job's worker, with its name, before its work
TEST(JobQueue, TheBeforeWorkHookRunsOnTheWorkerBeforeTheWork) {
  Queue q;
  FakeState s;
  const std::thread::id ui = std::this_thread::get_id();
  std::atomic<bool> release{false}, hooked_elsewhere{false}, work_after_hook{false};
  std::atomic<int> hooks{0};
  q.SetBeforeWork([&](const std::string& name) {
    if (name != "held") return;
    hooked_elsewhere = std::this_thread::get_id() != ui;
    ++hooks;
    while (!release) std::this_thread::yield();
  });
  ASSERT_TRUE(q.Submit("held", [&](const CancelFlag&) -> Queue::Apply {
    work_after_hook = hooks == 1;
    return [](FakeState& st) { st.applied.push_back("held"); };
  }));
  ASSERT_TRUE(q.Submit("other", [](const CancelFlag&) -> Queue::Apply {
    return [](FakeState& st) { st.applied.push_back("other"); };
  }));
  // the other job is not held
  ApplyUntil(q, s, 1);
  EXPECT_EQ(s.applied, std::vector<std::string>{"other"});
  EXPECT_TRUE(q.busy("held"));
  release = true;
  ApplyUntil(q, s, 1);
  EXPECT_EQ(s.applied, (std::vector<std::string>{"other", "held"}));
  EXPECT_TRUE(hooked_elsewhere);
  EXPECT_TRUE(work_after_hook);
  // cleared: a job runs without it
  q.SetBeforeWork(nullptr);
  ASSERT_TRUE(q.Submit("held", [](const CancelFlag&) -> Queue::Apply { return nullptr; }));
  ApplyUntil(q, s, 1);
  EXPECT_EQ(hooks, 1);
}

TEST(JobQueue, OneJobPerNameUntilItsResultIsApplied) {
  Queue q;
  FakeState s;
  std::atomic<bool> release{false};
  ASSERT_TRUE(q.Submit("x", [&](const CancelFlag&) -> Queue::Apply {
    while (!release) std::this_thread::yield();
    return [](FakeState& st) { st.applied.push_back("x1"); };
  }));
  EXPECT_FALSE(q.Submit("x", [](const CancelFlag&) -> Queue::Apply { return {}; }));
  EXPECT_EQ(q.Busy(), std::vector<std::string>{"x"});
  release = true;
  ApplyUntil(q, s, 1);
  EXPECT_TRUE(q.Submit("x", [](const CancelFlag&) -> Queue::Apply {
    return [](FakeState& st) { st.applied.push_back("x2"); };
  }));
  ApplyUntil(q, s, 1);
  EXPECT_EQ(s.applied, (std::vector<std::string>{"x1", "x2"}));
}

TEST(JobQueue, AThrowingJobBecomesALogErrorNamingIt) {
  Queue q;
  FakeState s;
  q.Submit("pusher.preview", [](const CancelFlag&) -> Queue::Apply { throw std::runtime_error("no policy"); });
  q.Submit("apply", [](const CancelFlag&) -> Queue::Apply {
    return [](FakeState&) { throw std::runtime_error("bad result"); };
  });
  ApplyUntil(q, s, 2);
  ASSERT_EQ(s.log.errors.size(), 2u);
  std::sort(s.log.errors.begin(), s.log.errors.end());
  EXPECT_EQ(s.log.errors[0], "apply: applying the result failed: bad result");
  EXPECT_EQ(s.log.errors[1], "pusher.preview failed: no policy");
}

TEST(JobQueue, CancelStopsAJobThatChecksItsFlag) {
  Queue q;
  FakeState s;
  q.Submit("long", [](const CancelFlag& cancel) -> Queue::Apply {
    while (!cancel.cancelled()) std::this_thread::yield();
    return [](FakeState& st) { st.applied.push_back("cancelled"); };
  });
  q.Cancel("other");
  EXPECT_TRUE(q.busy("long"));
  q.Cancel("long");
  ApplyUntil(q, s, 1);
  EXPECT_EQ(s.applied, std::vector<std::string>{"cancelled"});
}

TEST(JobQueue, ManyJobsAtOnceEachAppliedOnceInFinishingOrder) {
  std::atomic<int> ran{0};  // outlives the queue's jobs
  Queue q;
  FakeState s;
  constexpr int kJobs = 16;
  // each job waits at a gate of its own; destroyed before the queue, so the queue never joins a
  // job that still waits
  struct Gates {
    std::vector<std::shared_ptr<Gate>> g;
    ~Gates() {
      for (auto& x : g) x->Open();
    }
  } gates;
  for (int i = 0; i < kJobs; ++i) {
    const std::string name = "job" + std::to_string(i);
    auto gate = std::make_shared<Gate>();
    gates.g.push_back(gate);
    ASSERT_TRUE(q.Submit(name, [&ran, gate, name](const CancelFlag&) -> Queue::Apply {
      gate->Hold();
      ++ran;
      return [name](FakeState& st) { st.applied.push_back(name); };
    }));
  }
  // let them go one by one in an order unlike the submission order, each once the one before has
  // finished; half of them are applied in one call while the rest still wait, then the rest in one
  const std::vector<int> order = {5, 11, 0, 15, 3, 8, 14, 1, 9, 6, 12, 2, 10, 7, 13, 4};
  std::vector<std::string> finishing;
  for (int k = 0; k < kJobs; ++k) {
    const std::string name = "job" + std::to_string(order[k]);
    EXPECT_FALSE(q.finished(name));
    gates.g[order[k]]->Open();
    const auto start = std::chrono::steady_clock::now();
    while (!q.finished(name)) {
      ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30)) << name << " did not finish";
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    finishing.push_back(name);
    if (k == kJobs / 2 - 1) {
      EXPECT_EQ(q.ApplyFinished(s), kJobs / 2);
      EXPECT_EQ(s.applied, finishing);
      EXPECT_FALSE(q.finished(name));  // applied: gone from the queue
    }
  }
  EXPECT_EQ(q.ApplyFinished(s), kJobs / 2);
  EXPECT_EQ(s.applied, finishing);
  EXPECT_EQ(ran.load(), kJobs);
  EXPECT_TRUE(q.idle());
}

// the at-point hook: on the job's worker, with the names the job passes, where the work passes
// them; a job held there has not finished
TEST(JobQueue, TheAtPointHookHoldsAJobWhereItsWorkSaysSo) {
  std::atomic<bool> hooked_elsewhere{false}, before_point{false}, after_point{false};  // outlive the job
  const std::thread::id ui = std::this_thread::get_id();
  Queue q;
  FakeState s;
  auto gate = std::make_shared<Gate>();
  // destroyed before the queue: whatever happens, the job is let go before it is joined
  struct OpenAtExit {
    std::shared_ptr<Gate> gate;
    ~OpenAtExit() { gate->Open(); }
  } open_at_exit{gate};
  q.SetAtPoint([&, gate](const std::string& job, const std::string& point) {
    if (job != "solve" || point != "plan") return;
    hooked_elsewhere = std::this_thread::get_id() != ui;
    gate->Hold();
  });
  ASSERT_TRUE(q.Submit("solve", [&q, &before_point, &after_point](const CancelFlag&) -> Queue::Apply {
    before_point = true;
    q.AtPoint("solve", "other");
    q.AtPoint("solve", "plan");
    after_point = true;
    return [](FakeState& st) { st.applied.push_back("solve"); };
  }));
  ASSERT_TRUE(gate->WaitHeld());
  EXPECT_TRUE(hooked_elsewhere);
  EXPECT_TRUE(before_point);
  EXPECT_FALSE(after_point);
  EXPECT_FALSE(q.finished("solve"));
  EXPECT_EQ(q.ApplyFinished(s), 0);
  gate->Open();
  ApplyUntil(q, s, 1);
  EXPECT_TRUE(after_point);
  EXPECT_EQ(s.applied, std::vector<std::string>{"solve"});
  // cleared: AtPoint does nothing
  q.SetAtPoint(nullptr);
  q.AtPoint("solve", "plan");
}

TEST(JobQueue, ShutdownCancelsAndWaitsAndDropsResults) {
  FakeState s;
  std::atomic<int> stopped{0};
  {
    Queue q;
    for (const char* name : {"a", "b", "c"}) {
      q.Submit(name, [&stopped](const CancelFlag& cancel) -> Queue::Apply {
        while (!cancel.cancelled()) std::this_thread::yield();
        ++stopped;
        return [](FakeState& st) { st.applied.push_back("late"); };
      });
    }
    q.Shutdown();
    EXPECT_EQ(stopped.load(), 3);
    EXPECT_TRUE(q.idle());
    EXPECT_EQ(q.ApplyFinished(s), 0);
  }
  EXPECT_TRUE(s.applied.empty());
}

}  // namespace
}  // namespace pushtamp::ui
