// The discrete model linearised about steady straight cruise along +x at speed v0 > 0.
// The hovercraft is underactuated: at rest (v0 = 0, no thrust) the sideways motion (y, vy) does
// not respond to any input at first order, so its linearisation there is not controllable; at
// cruise the thrust turns a heading error into sideways acceleration (dvy/dtheta = 2 u0 / m).
//
// Error coordinates: e = x - x_ref with x_ref(t) = (v0 t, v0, 0, 0, 0, 0) moving at v0 under
// the cruise input u0. The model is invariant to translations, so
//   e+ = F(x_ref + e, u0 + du) - x_ref+ = A e + B du + O(|e|^2 + |du|^2)
// with A, B the Jacobians of VehicleModel::step at (x_ref(0), u0), for every t. The law
// u = u0 + K e applies in the reference's frame (errors rotated by the reference heading): the
// dynamics are equivariant under rotations of the plane.
#pragma once

#include "common/core/types.h"
#include "common/core/vehicle_model.h"

namespace dnmpc {

struct CruiseLinearization {
  double cruise_speed_mps = 0.0;  // v0
  State cruise_state;             // x_ref(0) = (0, v0, 0, 0, 0, 0)
  Input cruise_input;             // u0 = VehicleModel::cruiseInput(v0)
  StateMatrix A;                  // dF/dx at (x_ref, u0)
  InputMatrix B;                  // dF/du at (x_ref, u0)
};

// Throws std::invalid_argument for v0 <= 0 (or not finite) and when (A, B) is not controllable.
CruiseLinearization linearizeAtCruise(const VehicleModel& model, double speed_mps);

// Rank of the Kalman matrix [B, AB, ..., A^5 B], rows normalised so that the mixed units of the
// states do not decide it; singular values below relative_tolerance * largest count as zero.
int controllabilityRank(const StateMatrix& A, const InputMatrix& B,
                        double relative_tolerance = 1e-9);

}  // namespace dnmpc
