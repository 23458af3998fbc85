#include "server/worker_pool.h"

#include <algorithm>

namespace remesh::server {

WorkerPool::WorkerPool(int workers, int max_queue)
    : n_workers_(std::max(1, workers)), max_queue_(std::max(0, max_queue)) {
  threads_.reserve(n_workers_);
  for (int i = 0; i < n_workers_; ++i) threads_.emplace_back([this] { loop(); });
}

WorkerPool::~WorkerPool() { stop(); }

std::optional<int> WorkerPool::try_submit(std::function<void()> task) {
  {
    std::lock_guard lock(mu_);
    const int busy = running_ + static_cast<int>(queue_.size());
    if (stopping_ || busy >= workers() + max_queue_) return std::nullopt;
    queue_.push_back(std::move(task));
    cv_.notify_one();
    return std::max(0, busy - workers());
  }
}

bool WorkerPool::has_room() const {
  std::lock_guard lock(mu_);
  return !stopping_ && running_ + static_cast<int>(queue_.size()) < workers() + max_queue_;
}

int WorkerPool::queue_depth() const {
  std::lock_guard lock(mu_);
  return static_cast<int>(queue_.size());
}

int WorkerPool::running() const {
  std::lock_guard lock(mu_);
  return running_;
}

bool WorkerPool::wait_idle(std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(mu_);
  return idle_cv_.wait_until(lock, deadline, [this] { return running_ == 0 && queue_.empty(); });
}

void WorkerPool::stop() {
  std::vector<std::thread> threads;
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
    cv_.notify_all();
    threads.swap(threads_);
  }
  for (auto& t : threads) t.join();
}

void WorkerPool::loop() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      task = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    try {
      task();
    } catch (...) {
      // Tasks report their own errors; never let one take the worker down.
    }
    {
      std::lock_guard lock(mu_);
      --running_;
    }
    idle_cv_.notify_all();
  }
}

}  // namespace remesh::server
