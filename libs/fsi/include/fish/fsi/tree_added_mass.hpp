// The added mass of a whole tree moving rigidly, beyond the sum of its bodies' own estimates.
//
// A backend's added-mass estimate is per body: each link of an articulated swimmer seen alone.
// The fluid sees the chain: a straight eel of 8 links, each an ellipse of length l/8, has a
// lateral added mass of about 8 rho pi (l/16)^2 in the sum of its links' estimates, but
// rho pi (l/2)^2 as one plate of length l (8 times more; 2D, Lamb sec. 72). With a pressure
// solve that gives the fluid's reaction within the step (the ib backend's weighted projection),
// explicit coupling then under-stabilises the reference body's free motion.
//
// The tree's rigid added mass is estimated as that of its equivalent ellipse (ellipsoid): the solid
// of the tree's mass, centre and principal central moments at the given pose (potential flow,
// fish/geometry/potential_flow.hpp). The correction is its excess over the bodies' estimates
// moved to the reference body, both at the reference body's origin in its frame; its negative
// part (directions where the bodies' own estimates already exceed the whole's, e.g. along a
// slender chain) is dropped, so that the correction only adds inertia.
#pragma once

#include <vector>

#include "fish/mbd/data.hpp"
#include "fish/mbd/model.hpp"

namespace fish::fsi {

// data: after forward_kinematics at the pose the estimate is for. body_estimates: one per body,
// each in its body frame at its origin. rho: fluid density. Returns a symmetric positive
// semidefinite 6x6 at the reference body's origin, in its frame (zero for a one-body model).
mbd::Mat6 tree_added_mass_excess(const mbd::Model& model, const mbd::Data& data, const std::vector<mbd::Mat6>& body_estimates,
                                 int dimension, double rho);

}  // namespace fish::fsi
