#pragma once
/// @file cancel.h
/// Cooperative cancellation polled by the pipeline between iterations.

#include <atomic>
#include <chrono>
#include <optional>

namespace remesh {

/// Thread-safe cancellation flag with an optional deadline. Copy the pointer, not the token.
class CancelToken {
 public:
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  void set_deadline(std::chrono::steady_clock::time_point t) {
    deadline_ns_.store(t.time_since_epoch().count(), std::memory_order_relaxed);
  }
  /// True once cancel() was called or the deadline passed.
  bool is_cancelled() const {
    if (cancelled_.load(std::memory_order_relaxed)) return true;
    const auto d = deadline_ns_.load(std::memory_order_relaxed);
    return d != 0 && std::chrono::steady_clock::now().time_since_epoch().count() >= d;
  }
  /// The deadline, when one is set.
  std::optional<std::chrono::steady_clock::time_point> deadline() const {
    const auto d = deadline_ns_.load(std::memory_order_relaxed);
    if (d == 0) return std::nullopt;
    return std::chrono::steady_clock::time_point(std::chrono::steady_clock::duration(d));
  }
  /// True once cancel() was called (the deadline aside).
  bool cancel_requested() const { return cancelled_.load(std::memory_order_relaxed); }
  /// True when the deadline (not an explicit cancel) is what stopped the job.
  bool deadline_passed() const {
    const auto d = deadline_ns_.load(std::memory_order_relaxed);
    return d != 0 && std::chrono::steady_clock::now().time_since_epoch().count() >= d;
  }

 private:
  std::atomic<bool> cancelled_{false};
  std::atomic<long long> deadline_ns_{0};
};

}  // namespace remesh
