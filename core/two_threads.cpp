#include "core/two_threads.h"

#include "core/usable_cores.h"

#include <atomic>
#include <chrono>
#include <exception>
#include <system_error>
#include <thread>
#include <utility>

namespace rheo {

// The second thread. A solve's halves (core/split_lu.h) take tenths of a
// millisecond, and a hand-off through a mutex and condition variables cost about 25 us of that on the
// CI machine kind; so each side first spins on the hand-off's counter for up to 0.1 ms (1 us a hand-off)
// and only then sleeps on it (C++20 atomic wait, a futex).
struct TwoThreads::Worker {
  std::atomic<unsigned> posted{0}, done{0};  // jobs handed to the worker, jobs it finished
  std::atomic<bool> stop{false};
  const std::function<void(int)>* job = nullptr;
  std::thread thread;

  Worker() : thread([this] { loop(); }) {}
  ~Worker() {
    stop = true;
    posted.fetch_add(1);
    posted.notify_one();
    thread.join();
  }
  // Until the counter leaves `from`, spinning first.
  static unsigned awaitChange(const std::atomic<unsigned>& counter, unsigned from) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(100);
    for (;;) {
      const unsigned now = counter.load(std::memory_order_acquire);
      if (now != from) return now;
      if (std::chrono::steady_clock::now() > until) break;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    counter.wait(from, std::memory_order_acquire);
    return counter.load(std::memory_order_acquire);
  }
  void loop() {
    unsigned seen = 0;
    for (;;) {
      seen = awaitChange(posted, seen);
      if (stop) return;
      try {
        (*job)(1);
      } catch (...) {  // handed to the caller once both halves have ended
        failure = std::current_exception();
      }
      done.store(seen, std::memory_order_release);
      done.notify_one();
    }
  }
  // Half 0 here, half 1 on the worker; returns (or throws what either threw) once both have ended.
  void runBoth(const std::function<void(int)>& f) {
    job = &f;
    const unsigned ticket = posted.fetch_add(1, std::memory_order_acq_rel) + 1;
    posted.notify_one();
    std::exception_ptr own;
    try {
      f(0);
    } catch (...) {
      own = std::current_exception();
    }
    for (unsigned d = done.load(std::memory_order_acquire); d != ticket;) d = awaitChange(done, d);
    if (own) std::rethrow_exception(own);
    if (failure) std::rethrow_exception(std::exchange(failure, nullptr));
  }
  std::exception_ptr failure;  // the worker's, published by `done`
};

TwoThreads::TwoThreads() {
  // A second thread only with a second core: the hand-offs spin briefly, which on one core would only
  // steal time from the other half.
  if (usableCores() > 1) {
    try {
      worker_ = std::make_unique<Worker>();
    } catch (const std::system_error&) {  // no thread to be had: the halves one after the other
    }
  }
}

TwoThreads::~TwoThreads() = default;

void TwoThreads::run(const std::function<void(int half)>& job) {
  if (worker_) {
    worker_->runBoth(job);
  } else {
    job(0);
    job(1);
  }
}

}  // namespace rheo
