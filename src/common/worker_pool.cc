#include "common/worker_pool.h"

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace formation {
namespace {

// About half a millisecond of spinning before a worker sleeps: the next part of a step comes
// within microseconds, and a sleeping worker takes tens of microseconds to wake.
constexpr int kSpins = 200000;

void Relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

int CoreCount() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { Work(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void WorkerPool::RunChunks() {
  for (int chunk; (chunk = next_chunk_.fetch_add(1)) < chunks_;) {
    try {
      (*work_)(chunk);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
    chunks_done_.fetch_add(1, std::memory_order_release);
  }
}

void WorkerPool::Run(int chunks, const std::function<void(int)>& work) {
  if (workers_.empty() || chunks <= 1) {
    for (int chunk = 0; chunk < chunks; ++chunk) work(chunk);
    return;
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // A worker that woke late for the previous Run may still be looking for chunks: the
    // fields change only once none is.
    while (busy_.load(std::memory_order_acquire) > 0) {
      lock.unlock();
      Relax();
      lock.lock();
    }
    work_ = &work;
    chunks_ = chunks;
    next_chunk_.store(0);
    chunks_done_.store(0);
    error_ = nullptr;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  RunChunks();
  while (chunks_done_.load(std::memory_order_acquire) < chunks) Relax();
  if (error_) std::rethrow_exception(error_);
}

void WorkerPool::Work() {
  long seen = 0;
  for (;;) {
    // Spin for the next Run, then sleep until it comes.
    for (int spin = 0; spin < kSpins && generation_.load(std::memory_order_acquire) == seen;
         ++spin) {
      Relax();
    }
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load() != seen; });
      seen = generation_.load();
      if (stopping_) return;
      busy_.fetch_add(1, std::memory_order_relaxed);
    }
    RunChunks();
    busy_.fetch_sub(1, std::memory_order_release);
  }
}

}  // namespace formation
