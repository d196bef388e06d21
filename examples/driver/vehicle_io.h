// ============================================================================================
//  YOUR ROBOT'S I/O GOES HERE.
//
//  A driver connects one vehicle to its dnmpc agent (docs/vehicle-interface.md). Everything
//  robot-specific is behind this interface: replace StandInPlant with a class that reads your
//  sensors (state estimate in the world frame) and sends thrusts to your actuators. The rest of
//  the template (fleet_link.h: DDS; driver_main.cc: timing, watchdog) stays as it is.
// ============================================================================================
#pragma once

#include <array>
#include <cstdint>

namespace dnmpc_driver {

// x [m], vx [m/s], y [m], vy [m/s] in the world frame (x east, y north), theta [rad] from the
// x axis counter-clockwise, omega [rad/s]: the order of idl/dnmpc.idl's VehicleState.
using VehicleStateValues = std::array<double, 6>;

class VehicleIo {
 public:
  virtual ~VehicleIo() = default;
  // The vehicle's state at run time t_ns (ns since step 0; the driver calls this at the start
  // of every step k, t_ns = k T). A real robot returns its newest state estimate.
  virtual VehicleStateValues readSensors(std::int64_t t_ns) = 0;
  // Apply these thrusts from run time t_ns on and hold them until the next call (zero-order
  // hold). Zero thrust on both is the safe action the watchdog takes.
  virtual void applyThrust(std::int64_t t_ns, double right_thrust_n, double left_thrust_n) = 0;
};

// The stand-in for a robot: the paper's hovercraft (docs/design/model-and-errata.md) with the
// project's default parameters, integrated by one classical RK4 step per interval between two
// calls (at most one sample time each). It is the model the controller plans with and the
// plant dnmpc-sim flies without disturbances, computed in the same order, so a lockstep run with
// it is the in-process run.
class StandInPlant : public VehicleIo {
 public:
  StandInPlant(const VehicleStateValues& initial_state, std::int64_t sample_time_ns);
  VehicleStateValues readSensors(std::int64_t t_ns) override;
  void applyThrust(std::int64_t t_ns, double right_thrust_n, double left_thrust_n) override;

 private:
  void advanceTo(std::int64_t t_ns);
  VehicleStateValues state_;
  std::int64_t time_ns_ = 0;  // run time of state_
  std::int64_t sample_time_ns_;
  double right_n_ = 0.0;
  double left_n_ = 0.0;
};

}  // namespace dnmpc_driver
