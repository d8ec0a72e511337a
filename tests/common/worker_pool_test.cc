#include "common/worker_pool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace formation {
namespace {

TEST(WorkerPool, EveryChunkRunsOnceInEveryRun) {
  for (int threads : {1, 2, 3, 8}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int run = 0; run < 2000; ++run) {
      const int chunks = 1 + run % 7;
      std::vector<int> hits(chunks, 0);
      pool.Run(chunks, [&](int chunk) { ++hits[chunk]; });
      ASSERT_EQ(std::count(hits.begin(), hits.end(), 1), chunks) << threads << " threads";
    }
  }
}

TEST(WorkerPool, PartsCoverTheRangeOnceWhateverTheThreads) {
  for (int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    for (int count : {0, 1, 100, 1023, 1024, 5000}) {
      std::vector<int> hits(count, 0);
      ForEachPart(&pool, 0, count, 512, [&](int begin, int end) {
        for (int i = begin; i < end; ++i) ++hits[i];
      });
      EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), count) << threads << " " << count;
    }
  }
  std::vector<int> hits(10, 0);
  ForEachPart(nullptr, 3, 10, 1, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) ++hits[i];
  });
  EXPECT_EQ(std::accumulate(hits.begin(), hits.end(), 0), 7);
}

TEST(WorkerPool, AnExceptionInAChunkReachesTheCaller) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.Run(4,
                        [](int chunk) {
                          if (chunk == 3) throw std::runtime_error("chunk 3");
                        }),
               std::runtime_error);
  // The pool still works afterwards.
  int sum = 0;
  std::mutex mutex;
  pool.Run(4, [&](int chunk) {
    std::lock_guard<std::mutex> lock(mutex);
    sum += chunk;
  });
  EXPECT_EQ(sum, 6);
}

}  // namespace
}  // namespace formation
