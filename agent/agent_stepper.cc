#include "agent/agent_stepper.h"

#include <stdexcept>

namespace dnmpc {

AgentStepper::AgentStepper(AgentCore* core, DelayInbox* inbox, const ScenarioSettings& scenario,
                           int agent_id, bool external_vehicle)
    : core_(core),
      inbox_(inbox),
      plant_(scenario, agent_id),
      external_vehicle_(external_vehicle),
      state_(core->settings().initial_state) {}

PlannedFrom AgentStepper::plan(std::uint64_t n, std::int64_t now_ns,
                               const VehicleMeasurement* measurement,
                               std::optional<double> compensation_s, AgentStepOutput* out) {
  if (external_vehicle_ && measurement == nullptr) {
    throw std::invalid_argument("AgentStepper::plan: an external vehicle needs its measurement");
  }
  released_.clear();
  inbox_->release(now_ns, &released_);
  core_->receive(released_, now_ns, out);
  PlannedFrom from;
  from.measured_ns = now_ns;
  State measured;
  if (external_vehicle_) {
    measured = measurement->state;
    from.measured_ns = measurement->stamp_ns;
    state_ = measured;  // the truth is the vehicle's: the logs show what it measured
  } else {
    measured = plant_.measure(n, state_);
  }
  from.measurement_age_s = static_cast<double>(now_ns - from.measured_ns) * 1e-9;
  if (compensation_s) {
    from.predicted_s = from.measurement_age_s + *compensation_s;
    measured = core_->model().predict(measured, applied_input_, from.predicted_s);
  }
  core_->step(n, now_ns, measured, out);
  out->report.state = state_;  // the log has the true state, the controller the measured
  return from;
}

void AgentStepper::actuate(std::uint64_t n, const Input& input, double command_delay_s) {
  if (!external_vehicle_) {
    state_ = plant_.stepHeld(n, state_, applied_input_, input, command_delay_s);
  }
  applied_input_ = input;
}

void AgentStepper::coast(std::uint64_t n) {
  if (!external_vehicle_) state_ = plant_.step(n, state_, applied_input_);
}

}  // namespace dnmpc
