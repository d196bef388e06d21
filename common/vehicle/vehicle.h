// A vehicle model as the controller, the plant and the tools see it: named, unit-tagged state
// and input components, a position in 2D or 3D, a heading, discrete dynamics with exact first
// and second derivatives, box bounds, path constraints beyond the boxes, and the cruise that
// the terminal design linearises about. Sizes are the model's; every vector here is an
// Eigen::VectorXd in the model's component order (description().states, .inputs).
//
// A model is written once as a class with its dynamics templated on the scalar
// (autodiff_vehicle.h derives the derivatives) or with closed forms (hovercraft.h), and
// registered in vehicle_registry.cc.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/vehicle/vehicle_parameters.h"

namespace dnmpc {

// One component of a state or input vector. `name` is also its CSV column (unit in the name,
// as the hovercraft's x_m or u_right_n).
struct VectorComponent {
  std::string name;
  std::string unit;
  std::string meaning;
};

struct VehicleDescription {
  std::string model;                     // the registered name, e.g. "unicycle"
  std::string summary;                   // one line
  std::vector<VectorComponent> states;
  std::vector<VectorComponent> inputs;
  std::vector<int> position_indices;     // the state components of the position: (x, y[, z])
};

// lower <= v <= upper componentwise; +-infinity where unbounded.
struct BoxBounds {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

// Steady straight motion: the state at a position with the given heading and speed, and the
// input that holds it.
struct Cruise {
  Eigen::VectorXd state;
  Eigen::VectorXd input;
};

class Vehicle {
 public:
  using Vector = Eigen::VectorXd;
  using Matrix = Eigen::MatrixXd;
  using ConstRef = const Eigen::Ref<const Eigen::VectorXd>&;

  explicit Vehicle(double sample_time_s);
  virtual ~Vehicle() = default;

  virtual const VehicleDescription& description() const = 0;
  virtual const ParameterValues& parameters() const = 0;

  int stateSize() const { return static_cast<int>(description().states.size()); }
  int inputSize() const { return static_cast<int>(description().inputs.size()); }
  int positionDimension() const { return static_cast<int>(description().position_indices.size()); }
  double sampleTime() const { return sample_time_s_; }

  Vector position(ConstRef x) const;
  virtual Vector velocity(ConstRef x) const = 0;  // world frame, positionDimension() components
  virtual double heading(ConstRef x) const = 0;   // yaw [rad]: the frame formation offsets use

  virtual Vector continuousDynamics(ConstRef x, ConstRef u) const = 0;
  // The state h >= 0 after x with u held (one RK4 step of length h), into `next`.
  virtual void integrateInto(ConstRef x, ConstRef u, double h, Eigen::Ref<Vector> next) const = 0;
  // x+ = F(x, u) over one sample time into `next`, and its Jacobians A = dF/dx, B = dF/du
  // (resized once: no allocation in steady state).
  virtual void stepInto(ConstRef x, ConstRef u, Eigen::Ref<Vector> next, Matrix* dfdx,
                        Matrix* dfdu) const = 0;
  // The same, returning the state (allocates).
  Vector integrate(ConstRef x, ConstRef u, double h) const;
  Vector step(ConstRef x, ConstRef u) const { return integrate(x, u, sample_time_s_); }
  Vector step(ConstRef x, ConstRef u, Matrix* dfdx, Matrix* dfdu) const;
  // sum_i weights(i) d^2 F_i / dz^2 over z = (x, u), (nx + nu) square.
  virtual void contractedStepHessian(ConstRef x, ConstRef u, ConstRef weights,
                                     Matrix* hessian) const = 0;
  // The state duration_s >= 0 after x with u held: RK4 in equal pieces no longer than T.
  Vector predict(ConstRef x, ConstRef u, double duration_s) const;

  virtual const BoxBounds& stateBounds() const = 0;
  virtual const BoxBounds& inputBounds() const = 0;

  // Path constraints lower <= c(x, u) <= upper that the boxes cannot say (the multirotor's
  // tilt cone and thrust range); none by default.
  virtual int pathConstraintCount() const { return 0; }
  virtual const BoxBounds& pathConstraintBounds() const;
  // c(x, u) into `values` (count long) and, when jacobian is not null, dc/dz
  // (count x (nx + nu)).
  virtual void pathConstraintsInto(ConstRef x, ConstRef u, Eigen::Ref<Vector> values,
                                   Matrix* jacobian) const;
  Vector pathConstraints(ConstRef x, ConstRef u, Matrix* jacobian) const;  // allocates
  // Which entries of dc/dz can be nonzero (count x (nx + nu)); a model with path constraints
  // says (the default has none).
  virtual const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& pathConstraintSparsity() const;
  // sum_i weights(i) d^2 c_i / dz^2, (nx + nu) square.
  virtual void contractedPathHessian(ConstRef x, ConstRef u, ConstRef weights,
                                     Matrix* hessian) const;

  // Straight motion through `position` along heading_rad at speed_mps.
  virtual Cruise cruise(ConstRef position, double heading_rad, double speed_mps) const = 0;
  // The input a plant applies when asked for u: u within the boxes and the path constraints
  // (the nearest such input in the model's own sense).
  virtual Vector feasibleInput(ConstRef x, ConstRef u) const;

 private:
  double sample_time_s_;
};

}  // namespace dnmpc
