#pragma once
// Threads for the work of one control step of a large formation: the caller and threads − 1
// workers run a function over chunks of robots and meet again when all are done, about a
// thousand times per simulated second. Workers spin briefly before they sleep, since the next
// step's work usually comes within microseconds. Each chunk covers the same robots whatever
// thread runs it and every robot is computed by the same code, so results do not depend on
// the thread count.

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace formation {

/// Threads the machine runs at once (its cores), at least 1: the default of --threads, --jobs
/// and the PNG encoders.
int CoreCount();

class WorkerPool {
 public:
  /// `threads` in all, the caller included (≥ 1; 1 runs everything on the caller).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls work(chunk) once for every chunk in [0, chunks) and waits for all. An exception
  /// thrown by one is rethrown here (the first one; the others finish).
  void Run(int chunks, const std::function<void(int chunk)>& work);

 private:
  void Work();
  void RunChunks();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<long> generation_{0};  // one more for each Run
  std::atomic<int> next_chunk_{0};
  std::atomic<int> chunks_done_{0};
  std::atomic<int> busy_{0};  // workers inside RunChunks
  int chunks_ = 0;
  const std::function<void(int)>* work_ = nullptr;
  std::exception_ptr error_;
  std::mutex error_mutex_;
  bool stopping_ = false;
};

/// Calls f(b, e) over [begin, end) split into one contiguous part per thread of `pool`, or
/// once over the whole range when there is no pool or too few items (fewer than 2 ·
/// `min_per_part`) for the split to pay for the threads' meeting.
template <typename F>
void ForEachPart(WorkerPool* pool, int begin, int end, int min_per_part, const F& f) {
  const int count = end - begin;
  if (!pool || pool->threads() == 1 || count < 2 * min_per_part) {
    if (count > 0) f(begin, end);
    return;
  }
  const int parts = std::min(pool->threads(), count / min_per_part);
  const std::function<void(int)> part = [&](int p) {
    f(begin + static_cast<int>(static_cast<long>(count) * p / parts),
      begin + static_cast<int>(static_cast<long>(count) * (p + 1) / parts));
  };
  pool->Run(parts, part);
}

}  // namespace formation
