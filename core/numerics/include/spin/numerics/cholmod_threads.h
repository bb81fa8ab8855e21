#pragma once

namespace spin {

// CHOLMOD's supernodal factorisation asks OpenMP for 4 threads (a fixed num_threads clause) for its assembly
// loops, whatever the machine has, beside OpenBLAS's own threads; on 2 cores the 3 extra threads spin against
// the BLAS's. Call this on a thread before it factorises: OpenMP's dynamic adjustment then bounds every
// parallel region started from this thread (OpenMP's settings are per thread) to `threads`, by default one per
// two cores and at most CHOLMOD's 4 (so 1 on 2 cores, CHOLMOD's own 4 from 8 cores up); `threads` < 0 gives
// CHOLMOD back its unbounded request (for benchmarks). Looked up at run time in the OpenMP runtime CHOLMOD
// loaded, so nothing is linked for it; a no-op where there is none. Cheap after the first call on a thread.
void limitCholmodOpenMPThreads(int threads = 0);

} // namespace spin
