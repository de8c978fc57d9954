#pragma once

// the one place where the studio's background work is queued and its results applied (as
// mujoco's simulate keeps its physics thread apart from the ui). a job runs on a worker thread
// of its own with its own copies of what it needs (a scene, an oracle with its own gl context),
// never the studio state; it returns a function that the ui thread applies to the state at the
// start of a frame (JobQueue::ApplyFinished). so nothing a panel draws changes under it, and a
// frame never waits for a job.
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

class JobQueue {
 public:
  // what the ui thread does with a job's result
  using Apply = std::function<void(StudioState&)>;
  // the work itself, on the worker thread; a throw becomes a log error naming the job
  using Work = std::function<Apply(const CancelFlag&)>;

  JobQueue() = default;
  // Shutdown
  ~JobQueue();
  // cancels every job and waits for them; their results are dropped
  void Shutdown();
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  // starts `work` on a worker thread; false when a job of this name is still running or waiting
  // to be applied (one job per name: "pusher.preview", "hybrid", ...)
  bool Submit(const std::string& name, Work work);
  // asks the job to stop; its result (if it still hands one) is applied as usual
  void Cancel(const std::string& name);
  void CancelAll();
  // running or finished but not yet applied
  bool busy(const std::string& name) const;
  bool idle() const;
  std::vector<std::string> Busy() const;
  // applies finished jobs' results in the order they finished (ui thread, once a frame);
  // returns how many were applied
  int ApplyFinished(StudioState& state);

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
};

}  // namespace pushtamp::ui
