// The md2tool process's allocator policy, set once at the start of main.
#pragma once

namespace md2tool {

// glibc only (elsewhere nothing): blocks under a huge page (2 MiB) come from the heap, and freed
// heap is kept (up to 64 MiB at its top), so a convert's buffers of tens to hundreds of KB
// reuse pages already faulted in instead of each taking an mmap, its page faults and a munmap
// (dearer with helper threads: an unmap stops the other CPUs' TLBs). Larger blocks keep a
// mapping of their own, which the kernel can back with huge pages. glibc's default starts at
// 128 KiB and moves the threshold up only as mapped blocks are freed. docs/performance.md
// has the figures.
void tune_malloc();

}  // namespace md2tool
