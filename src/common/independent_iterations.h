#pragma once
// FORMATION_INDEPENDENT_ITERATIONS before a loop says that its iterations share no data (each
// reads and writes only its own elements of distinct arrays), so that GCC vectorises it
// without runtime alias checks. Clang builds only the fuzzers here; asked to vectorise these
// loops (`clang loop vectorize(assume_safety)`) it warns that it cannot, so it is not asked.

#if defined(__clang__)
#define FORMATION_INDEPENDENT_ITERATIONS
#else
#define FORMATION_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#endif
