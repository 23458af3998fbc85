#pragma once
/// @file allocator.h
/// The allocator settings of a process that runs jobs (remesh-client run and batch, the
/// service's remesh-worker).

#include <malloc.h>

namespace remesh {

/// Keeps blocks up to 64 MiB in the heap and the freed heap mapped (glibc's mallopt). A fresh
/// process would otherwise mmap and page-fault every large block anew on each use (glibc
/// raises its mmap threshold only as blocks are freed, and returns the top of the heap past
/// 128 KiB): a job's per-iteration arrays, mesh copies and hierarchies are that. Measured on
/// the 100k sphere adapt job through the CLI: 4.55 -> 4.0 s, 101k -> 38k page faults, peak
/// RSS 156 -> 160 MB. Call it once, first thing in main.
inline void keep_freed_memory_for_reuse() {
  ::mallopt(M_MMAP_THRESHOLD, 64 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace remesh
