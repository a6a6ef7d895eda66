#pragma once
// A job in two halves at once: half 0 on the caller's thread, half 1 on a second thread kept for it. The
// sparse LU's halves (core/split_lu.h) and the multigrid's (core/aggregation_multigrid.h) run on it. On a
// process with one usable core, or when no thread can be had, both halves run on the caller's thread, one
// after the other.
#include <functional>
#include <memory>

namespace rheo {

class TwoThreads {
public:
  TwoThreads();
  ~TwoThreads();
  TwoThreads(const TwoThreads&) = delete;
  TwoThreads& operator=(const TwoThreads&) = delete;

  /// job(0) here and job(1) on the second thread; returns once both have ended, and rethrows what either
  /// threw.
  void run(const std::function<void(int half)>& job);
  /// The halves run at the same time (the process has a second core and its thread started).
  bool parallel() const { return worker_ != nullptr; }

private:
  struct Worker;
  std::unique_ptr<Worker> worker_;
};

}  // namespace rheo
