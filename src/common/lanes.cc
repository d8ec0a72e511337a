#include "common/lanes.h"

#include <atomic>

namespace formation {
namespace {

std::atomic<bool> narrow_lanes{false};

bool CpuHasAvx2() {
#if FORMATION_HAS_WIDE_LANES
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace

bool WideLanes() { return !narrow_lanes.load(std::memory_order_relaxed) && CpuHasAvx2(); }

void UseNarrowLanes(bool narrow) { narrow_lanes.store(narrow, std::memory_order_relaxed); }

}  // namespace formation
