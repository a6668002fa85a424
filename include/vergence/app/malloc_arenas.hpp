// How many heaps glibc's malloc may keep for the server's threads (see malloc_arenas.cpp).
#pragma once

namespace vergence::app {

// The server runs ~100 threads (the HTTP pool sized for its stream cap, the loop, the cameras).
// glibc gives threads up to eight heaps ("arenas") per core, and each keeps what its threads
// freed at their busiest: in a 10-minute soak with clients coming and going the resident memory
// climbed 43 MB over five minutes as arena after arena reached its high-water mark (12 MB a
// minute at first), and flattened only then; with two arenas it stays ~75 MB lower from the
// start and flat. Call once, first thing in main, before any thread starts. MALLOC_ARENA_MAX in
// the environment still wins (glibc reads it itself), so an operator can choose otherwise.
inline constexpr int kMallocArenas = 2;
void limitMallocArenas();

}  // namespace vergence::app
