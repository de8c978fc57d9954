#pragma once

// the one place where the studio's background work is queued and its results applied (as
// mujoco's simulate keeps its physics thread apart from the ui). a job runs on a worker thread
// of its own with its own copies of what it needs (a scene, an oracle with its own gl context),
// never the studio state; it returns a function that the ui thread applies to the state at the
// start of a frame (JobQueue::ApplyFinished). so nothing a panel draws changes under it, and a
// frame never waits for a job.
#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace pushtamp::ui {

class StudioState;

// set by Cancel; a job checks it between its steps and returns early
class CancelFlag {
 public:
  bool cancelled() const { return flag_->load(); }
  void cancel() const { flag_->store(true); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_ = std::make_shared<std::atomic<bool>>(false);
};

template <class State>
class BasicJobQueue {
 public:
  // what the ui thread does with a job's result
  using Apply = std::function<void(State&)>;
  // the work itself, on the worker thread; a throw becomes a log error naming the job
  using Work = std::function<Apply(const CancelFlag&)>;

  BasicJobQueue() = default;
  // Shutdown
  ~BasicJobQueue() { Shutdown(); }
  // cancels every job and waits for them; their results are dropped
  void Shutdown();
  BasicJobQueue(const BasicJobQueue&) = delete;
  BasicJobQueue& operator=(const BasicJobQueue&) = delete;

  // starts `work` on a worker thread; false when a job of this name is still running or waiting
  // to be applied (one job per name: "pusher.preview", "hybrid", ...)
  bool Submit(const std::string& name, Work work);
  // asks the job to stop; its result (if it still hands one) is applied as usual
  void Cancel(const std::string& name);
  void CancelAll();
  // running or finished but not yet applied
  bool busy(const std::string& name) const;
  // finished (its work returned or threw) but not yet applied
  bool finished(const std::string& name) const;
  bool idle() const;
  std::vector<std::string> Busy() const;
  // called on a job's worker before its work, with the job's name (tests hold a job in flight
  // with it, so that what the ui does meanwhile does not depend on the machine's speed); set it
  // before submitting, nullptr clears it
  void SetBeforeWork(std::function<void(const std::string&)> hook);
  // called on a job's worker where its work passes a named point (the hybrid panel's job:
  // "optimistic plan", each time the solver has one), with the job's and the point's names, so
  // that a test can hold the job there as with SetBeforeWork; nullptr clears it
  void SetAtPoint(std::function<void(const std::string& job, const std::string& point)> hook);
  // on a job's worker: runs the at-point hook, if one is set
  void AtPoint(const std::string& job, const std::string& point) const;
  // applies finished jobs' results in the order they finished (ui thread, once a frame);
  // returns how many were applied
  int ApplyFinished(State& state);

 private:
  struct Job {
    std::string name;
    CancelFlag cancel;
    std::thread thread;
    bool done = false;  // guarded by mutex_
    Apply apply;
    long finished_order = 0;
  };
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<Job>> jobs_;
  long finished_ = 0;
  std::function<void(const std::string&)> before_work_;  // guarded by mutex_
  std::function<void(const std::string&, const std::string&)> at_point_;  // guarded by mutex_
};

// the studio's queue: results are applied to its state, a job's failure goes to its log
using JobQueue = BasicJobQueue<StudioState>;

// ---- the queue's members (a template: tests/ui/jobs_test.cpp runs it over a state of its own,
// without gl, so that the thread-sanitizer build builds it alone)

template <class State>
void BasicJobQueue<State>::Shutdown() {
  CancelAll();
  // join outside the lock: a finishing job takes it to mark itself done
  std::vector<std::unique_ptr<Job>> jobs;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs.swap(jobs_);
  }
  for (auto& job : jobs) {
    if (job->thread.joinable()) job->thread.join();
  }
}

template <class State>
bool BasicJobQueue<State>::Submit(const std::string& name, Work work) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& job : jobs_) {
    if (job->name == name) return false;
  }
  auto job = std::make_unique<Job>();
  job->name = name;
  Job* raw = job.get();
  const CancelFlag cancel = job->cancel;
  const auto before = before_work_;
  // the thread starts once the job is in the list; it only touches its own Job under the lock
  jobs_.push_back(std::move(job));
  raw->thread = std::thread([this, raw, cancel, name, before, work = std::move(work)] {
    Apply apply;
    try {
      if (before) before(name);
      apply = work(cancel);
    } catch (const std::exception& e) {
      const std::string what = e.what();
      apply = [name, what](State& state) { state.log.Error(name + " failed: " + what); };
    }
    std::lock_guard<std::mutex> lock(mutex_);
    raw->apply = std::move(apply);
    raw->done = true;
    raw->finished_order = ++finished_;
  });
  return true;
}

template <class State>
void BasicJobQueue<State>::Cancel(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& job : jobs_) {
    if (job->name == name) job->cancel.cancel();
  }
}

template <class State>
void BasicJobQueue<State>::CancelAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& job : jobs_) job->cancel.cancel();
}

template <class State>
bool BasicJobQueue<State>::busy(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& job : jobs_) {
    if (job->name == name) return true;
  }
  return false;
}

template <class State>
bool BasicJobQueue<State>::finished(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& job : jobs_) {
    if (job->name == name && job->done) return true;
  }
  return false;
}

template <class State>
void BasicJobQueue<State>::SetAtPoint(std::function<void(const std::string&, const std::string&)> hook) {
  std::lock_guard<std::mutex> lock(mutex_);
  at_point_ = std::move(hook);
}

template <class State>
void BasicJobQueue<State>::AtPoint(const std::string& job, const std::string& point) const {
  // called outside the lock: the hook may wait
  std::function<void(const std::string&, const std::string&)> hook;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    hook = at_point_;
  }
  if (hook) hook(job, point);
}

template <class State>
void BasicJobQueue<State>::SetBeforeWork(std::function<void(const std::string&)> hook) {
  std::lock_guard<std::mutex> lock(mutex_);
  before_work_ = std::move(hook);
}

template <class State>
bool BasicJobQueue<State>::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return jobs_.empty();
}

template <class State>
std::vector<std::string> BasicJobQueue<State>::Busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names;
  for (const auto& job : jobs_) names.push_back(job->name);
  return names;
}

template <class State>
int BasicJobQueue<State>::ApplyFinished(State& state) {
  std::vector<std::unique_ptr<Job>> finished;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = jobs_.begin(); it != jobs_.end();) {
      if ((*it)->done) {
        finished.push_back(std::move(*it));
        it = jobs_.erase(it);
      } else {
        ++it;
      }
    }
  }
  std::sort(finished.begin(), finished.end(),
            [](const auto& a, const auto& b) { return a->finished_order < b->finished_order; });
  for (auto& job : finished) {
    job->thread.join();  // it has marked itself done: this returns at once
    if (!job->apply) continue;
    try {
      job->apply(state);
    } catch (const std::exception& e) {
      state.log.Error(job->name + ": applying the result failed: " + e.what());
    }
  }
  return static_cast<int>(finished.size());
}

}  // namespace pushtamp::ui
