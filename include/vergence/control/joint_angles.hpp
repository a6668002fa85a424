// One joint's angle in a HeadAngles, by its Joint: the controllers, the planner and the depth's
// error bar go over the joints in a loop, where the struct names them one by one.
#pragma once

#include "vergence/config/config.hpp"
#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::control {

inline double& jointAngle(geometry::HeadAngles& a, Joint joint) {
  switch (joint) {
    case Joint::Pan: return a.pan_deg;
    case Joint::Tilt: return a.tilt_deg;
    case Joint::Left: return a.left_deg;
    case Joint::Right: break;
  }
  return a.right_deg;
}

inline double jointAngle(const geometry::HeadAngles& a, Joint joint) {
  return jointAngle(const_cast<geometry::HeadAngles&>(a), joint);
}

}  // namespace vergence::control
