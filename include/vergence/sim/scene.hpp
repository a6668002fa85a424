// The simulated room around the head: six walls of a box (2.2 m to the sides, 3.5 m ahead,
// 1.5 m behind, floor 1.3 m below, ceiling 1.4 m above) and two pieces of furniture, textured
// from a seed. The face is not part of it: it moves, and the renderer draws it last.
#pragma once

#include <vector>

#include "vergence/sim/textured_plane.hpp"

namespace vergence::sim {

class Scene {
 public:
  static constexpr double kMmPerTexturePixel = 5.0;

  static Scene room(unsigned seed);
  // Nothing at all: for tests that want only the billboard on a black frame.
  static Scene empty() { return Scene{}; }

  // In drawing order: the room's walls (a convex box seen from inside never overlaps
  // itself), then the furniture in front of them.
  const std::vector<TexturedPlane>& planes() const { return planes_; }

 private:
  std::vector<TexturedPlane> planes_;
};

}  // namespace vergence::sim
