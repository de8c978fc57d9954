#pragma once

// holds work on a worker thread until the test opens the gate, so what the test checks meanwhile
// does not depend on the machine's speed

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace pushtamp::testing_support {

struct WorkerGate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  std::atomic<bool> held{false};
  // on the worker: waits until the gate is open
  void Hold() {
    std::unique_lock<std::mutex> lock(m);
    held = true;
    cv.wait(lock, [&] { return open; });
  }
  void Open() {
    {
      std::lock_guard<std::mutex> lock(m);
      open = true;
    }
    cv.notify_all();
  }
  void Close() {
    std::lock_guard<std::mutex> lock(m);
    open = false;
    held = false;
  }
  // until the work waits in Hold (60 s only guards against a hang)
  bool WaitHeld() const {
    const auto start = std::chrono::steady_clock::now();
    while (!held && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return held;
  }
};

}  // namespace pushtamp::testing_support
