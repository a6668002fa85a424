// Process memory figures (process_memory.hpp) from /proc and glibc's mallinfo2.
#include "vergence/app/process_memory.hpp"

#include <malloc.h>
#include <unistd.h>

#include <fstream>

namespace vergence::app {

ProcessMemory readProcessMemory() {
  ProcessMemory m;
  std::ifstream statm("/proc/self/statm");
  std::size_t size_pages = 0, resident_pages = 0;
  if (statm >> size_pages >> resident_pages) {
    m.resident_bytes = resident_pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  }
  const struct mallinfo2 info = mallinfo2();
  m.heap_in_use_bytes = info.uordblks + info.hblkhd;
  m.heap_free_bytes = info.fordblks;
  return m;
}

void releaseFreeMemory() { malloc_trim(0); }

}  // namespace vergence::app
