#pragma once
// Gravity on the boom as forces along the rods (the plant emulator's pose-dependent load).
//
// A point mass m at the drill bit weighs W = (0, 0, -m g) in the machine frame (z up). By virtual
// work, the force gravity exerts along rod i (positive extends, the sign of
// NonlinearCylinderParams::external_force_n) is the generalised force of the rod extension s_i:
//   F_i = W . d(bit)/d(s_i) = -m g dz_bit/ds_i,   i.e.  F = J_p^T W
// with J_p the position rows of Boom::forward_with_jacobian (revolute joints already through
// their mounting triangle: dq/ds = direction / lever arm). So F . ds = -m g dz for any small rod
// motion ds (what the tests check against finite differences of the forward kinematics), the
// swing joint, whose axis is vertical, carries none, and a prismatic joint carries the weight's
// component along its axis (-m g d_z for the feed).
#include "bolter/kinematics/boom.hpp"

namespace bolter::kinematics {

inline constexpr double kStandardGravityM_S2 = 9.80665;

// The rod forces (N, extending positive) of a point mass at the bit, at rod extensions s (within
// the strokes). Throws std::invalid_argument for a negative or non-finite mass or gravity.
Extensions gravity_rod_forces(const Boom& boom, const Extensions& s, double mass_kg,
                              double gravity_m_s2 = kStandardGravityM_S2);

}  // namespace bolter::kinematics
