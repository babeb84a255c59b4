#pragma once
// glibc malloc settings of every process (ProcessMain) and of bench/core_bench.cpp, so that the
// benchmark's figures are those of a process. Header-only: the benchmark links core alone.

#include <malloc.h>

namespace swarm::runtime {

/// Blocks of this size or more are mmapped, and unmapped when freed. Cyclone's receive buffers
/// are 1 MiB rings (Sizing/ReceiveBufferSize), allocated as they fill and freed once drained.
/// glibc raises its mmap threshold to a block's size when an mmapped block is freed, so every
/// later ring came from a thread arena instead, whose holes small allocations split: RSS rose
/// ~95 kB/min in simworld over 30 minutes (bench/soak.sh) while the heap in use stayed flat
/// (heaptrack). A fixed threshold keeps rings mmapped, and a freed ring goes back to the system.
inline constexpr int kMmapThresholdBytes = 256 * 1024;

/// Free memory at the top of a heap is returned to the system only beyond this. A fixed mmap
/// threshold also fixes glibc's trim threshold at its 128 KiB default, so a tick that allocates
/// and frees a few MB (the sparse path at N = 1024) gave the pages back and faulted them in
/// again every tick: 111 000 page faults and 2x the time in BM_CoordinatorTick/N:1024 (4.4 vs
/// 2.2 ms, docs/benchmarks.md). Retained memory is at most the peak a tick needs.
inline constexpr int kTrimThresholdBytes = 64 * 1024 * 1024;

/// Applies both; call before any thread starts.
inline void TuneMalloc() {
  mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
  mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes);
}

}  // namespace swarm::runtime
