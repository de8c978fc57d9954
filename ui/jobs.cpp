#include "ui/jobs.h"

#include <algorithm>

#include "ui/studio_state.h"

namespace pushtamp::ui {

JobQueue::~JobQueue() { Shutdown(); }

void JobQueue::Shutdown() {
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

bool JobQueue::Submit(const std::string& name, Work work) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& job : jobs_) {
    if (job->name == name) return false;
  }
  auto job = std::make_unique<Job>();
  job->name = name;
  Job* raw = job.get();
  const CancelFlag cancel = job->cancel;
  // the thread starts once the job is in the list; it only touches its own Job under the lock
  jobs_.push_back(std::move(job));
  raw->thread = std::thread([this, raw, cancel, name, work = std::move(work)] {
    Apply apply;
    try {
      apply = work(cancel);
    } catch (const std::exception& e) {
      const std::string what = e.what();
      apply = [name, what](StudioState& state) { state.log.Error(name + " failed: " + what); };
    }
    std::lock_guard<std::mutex> lock(mutex_);
    raw->apply = std::move(apply);
    raw->done = true;
    raw->finished_order = ++finished_;
  });
  return true;
}

void JobQueue::Cancel(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& job : jobs_) {
    if (job->name == name) job->cancel.cancel();
  }
}

void JobQueue::CancelAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& job : jobs_) job->cancel.cancel();
}

bool JobQueue::busy(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& job : jobs_) {
    if (job->name == name) return true;
  }
  return false;
}

bool JobQueue::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return jobs_.empty();
}

std::vector<std::string> JobQueue::Busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names;
  for (const auto& job : jobs_) names.push_back(job->name);
  return names;
}

int JobQueue::ApplyFinished(StudioState& state) {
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
