// Starting the load of memory that is read a little later, to overlap its latency with other
// work (the environment map's tables and texels, the hit triangle's indices).
#pragma once

namespace iblab {

/// Starts loading the cache line of p into every cache level. An asm statement rather than
/// __builtin_prefetch: GCC 12's pure-const analysis takes a function whose only effect is
/// __builtin_prefetch for a pure one and deletes calls to it, so every prefetch made through a
/// helper (the environment sample's, the vertices') vanished from trace_samples.
inline void prefetch(const void* p) {
#if defined(__x86_64__)
    asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
#else
    __builtin_prefetch(p);
#endif
}

}  // namespace iblab
