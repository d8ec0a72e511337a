#pragma once
// FORMATION_INDEPENDENT_ITERATIONS before a loop says that its iterations share no data (each
// reads and writes only its own elements of distinct arrays), so that the compiler vectorises
// it without runtime alias checks. GCC and clang spell the pragma differently.

#if defined(__clang__)
#define FORMATION_INDEPENDENT_ITERATIONS _Pragma("clang loop vectorize(assume_safety)")
#else
#define FORMATION_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#endif
