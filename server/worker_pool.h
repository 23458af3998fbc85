#pragma once
/// @file worker_pool.h
/// Fixed worker threads with a bounded waiting queue and non-blocking admission
/// (docs/SERVICE-NOTES.md §1.10): a full queue is refused at once, never waited for.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace remesh::server {

class WorkerPool {
 public:
  /// @param workers threads (>= 1); @param max_queue jobs that may wait beyond the running ones.
  WorkerPool(int workers, int max_queue);
  ~WorkerPool();  ///< stop()
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Queues `task` unless the pool is full or stopped.
  /// @return the number of jobs ahead of it (0 = a worker takes it at once), or nullopt.
  /// Tasks must not throw (an escaping exception is swallowed).
  std::optional<int> try_submit(std::function<void()> task);
  /// True when try_submit would currently succeed (advisory).
  bool has_room() const;

  int workers() const { return n_workers_; }
  int capacity() const { return max_queue_; }
  int queue_depth() const;  ///< jobs admitted but not started
  int running() const;      ///< jobs running now
  /// Blocks until nothing runs or waits, or until `deadline`; true when idle.
  bool wait_idle(std::chrono::steady_clock::time_point deadline) const;
  /// Refuses new tasks, runs what is queued, joins the threads. Idempotent.
  void stop();

 private:
  void loop();
  const int n_workers_;
  const int max_queue_;
  mutable std::mutex mu_;
  mutable std::condition_variable cv_;       // work available / stopping
  mutable std::condition_variable idle_cv_;  // a task finished
  std::deque<std::function<void()>> queue_;
  int running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace remesh::server
