#pragma once
// The vector loops of the step (the law over a level's followers, the ideal plant's RK4)
// compiled twice: for SSE2, two doubles a lane, which every x86-64 has, and for AVX2, four,
// which runs when the CPU has it. Both give the same bits: IEEE add, subtract, multiply,
// divide and comparisons round alike in either, and AVX2 brings no fused multiply-add (FMA is
// an ISA of its own, not enabled), so no product is contracted into a sum. Elsewhere than GCC
// on x86-64 there is one version.

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define FORMATION_HAS_WIDE_LANES 1
#else
#define FORMATION_HAS_WIDE_LANES 0
#endif

namespace formation {

/// Whether the AVX2 versions run: the CPU has AVX2 and UseNarrowLanes(true) is not in force.
bool WideLanes();

/// Runs the SSE2 versions (true) or the widest the CPU has (false, the default) from now on:
/// tests compare the two.
void UseNarrowLanes(bool narrow);

#if FORMATION_HAS_WIDE_LANES
// f's body inlined (flatten) into a function compiled for AVX2, where its loops vectorise
// four wide.
template <typename F>
[[gnu::target("avx2"), gnu::flatten]] inline void RunWide(const F& f) {
  f();
}
#endif
template <typename F>
[[gnu::flatten]] inline void RunNarrow(const F& f) {
  f();
}

/// Runs f, with its loops compiled for the widest lanes WideLanes() allows.
template <typename F>
inline void WithWidestLanes(const F& f) {
#if FORMATION_HAS_WIDE_LANES
  if (WideLanes()) return RunWide(f);
#endif
  RunNarrow(f);
}

}  // namespace formation
