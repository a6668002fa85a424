// What the server's memory is made of, for /metrics and the soak: resident pages, the heap
// the program holds, and what malloc keeps free for later. A resident size that rises while
// the heap in use stays flat is the allocator's retention, not a leak.
#pragma once

#include <cstddef>

namespace vergence::app {

struct ProcessMemory {
  std::size_t resident_bytes = 0;     // VmRSS (/proc/self/statm)
  std::size_t heap_in_use_bytes = 0;  // malloc's chunks in use, mmapped ones included
  std::size_t heap_free_bytes = 0;    // free chunks malloc keeps in its arenas
};

ProcessMemory readProcessMemory();

// Hands the arenas' free pages back to the kernel (malloc_trim). glibc returns only the top of
// a heap by itself; with ~100 threads sharing two arenas, free pages between live chunks stay
// resident at each arena's high-water mark (see main.cpp's housekeeping for when it runs).
void releaseFreeMemory();

}  // namespace vergence::app
