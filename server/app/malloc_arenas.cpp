// The arena cap of malloc_arenas.hpp.
#include "vergence/app/malloc_arenas.hpp"

#include <malloc.h>

#include <cstdlib>

namespace vergence::app {

void limitMallocArenas() {
  if (std::getenv("MALLOC_ARENA_MAX") != nullptr) return;
  mallopt(M_ARENA_MAX, kMallocArenas);
}

}  // namespace vergence::app
