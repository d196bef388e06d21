#include "common/nmpc/terms/tracking_terms.h"

#include <stdexcept>
#include <string>

namespace dnmpc {
namespace {

void requireSymmetric(const char* what, const Eigen::MatrixXd& w, int size) {
  if (w.rows() != size || w.cols() != size || !w.allFinite() ||
      (w - w.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + w.cwiseAbs().maxCoeff())) {
    throw std::invalid_argument(std::string(what) + ": the weight must be a finite symmetric " +
                                std::to_string(size) + " x " + std::to_string(size) + " matrix");
  }
}

}  // namespace

StateTrackingTerm::StateTrackingTerm(const char* name, const StageLayout& layout, int first_stage,
                                     int last_stage, const Eigen::MatrixXd& weight)
    : name_(name), layout_(layout), first_(first_stage), last_(last_stage), weight_(weight) {
  if (first_ < 1 || first_ > last_ || last_ > layout_.horizon) {
    throw std::invalid_argument(std::string(name) + ": stages must satisfy 1 <= first <= last <= N");
  }
  requireSymmetric(name, weight_, layout_.states);
  targets_.setZero(layout_.states, layout_.horizon + 1);
  error_.setZero(layout_.states);
  weighted_.setZero(layout_.states);
  block_.setZero(layout_.states, layout_.states);
}

void StateTrackingTerm::setTargets(const Eigen::MatrixXd& targets) {
  if (targets.rows() != layout_.states || targets.cols() != layout_.horizon + 1) {
    throw std::invalid_argument(std::string(name_) + ": targets must be nx x (N + 1)");
  }
  targets_ = targets;
}

double StateTrackingTerm::objective(const NlpPoint& at) const {
  double f = 0.0;
  for (int k = first_; k <= last_; ++k) {
    error_ = at.state(k) - targets_.col(k);
    weighted_.noalias() = weight_ * error_;
    f += error_.dot(weighted_);
  }
  return f;
}

void StateTrackingTerm::addObjectiveGradient(const NlpPoint& at,
                                             Eigen::Ref<Eigen::VectorXd> gradient) const {
  for (int k = first_; k <= last_; ++k) {
    error_ = at.state(k) - targets_.col(k);
    gradient.segment(layout_.stateOffset(k), layout_.states).noalias() += 2.0 * weight_ * error_;
  }
}

void StateTrackingTerm::hessianStructure(SparseEntries* entries) const {
  for (int k = first_; k <= last_; ++k) addLowerTriangle(layout_.stateOffset(k), layout_.states, entries);
}

void StateTrackingTerm::hessianValues(const NlpPoint&, double objective_factor,
                                      const Eigen::Ref<const Eigen::VectorXd>&,
                                      double* values) const {
  block_ = (2.0 * objective_factor) * weight_;
  for (int k = first_; k <= last_; ++k) values = writeLowerTriangle(block_, values);
}

InputTrackingTerm::InputTrackingTerm(const StageLayout& layout, const Eigen::MatrixXd& weight)
    : layout_(layout), weight_(weight) {
  requireSymmetric("input tracking", weight_, layout_.inputs);
  reference_.setZero(layout_.inputs, layout_.horizon);
  error_.setZero(layout_.inputs);
  weighted_.setZero(layout_.inputs);
  block_.setZero(layout_.inputs, layout_.inputs);
}

void InputTrackingTerm::setReference(const Eigen::MatrixXd& reference) {
  if (reference.rows() != layout_.inputs || reference.cols() != layout_.horizon) {
    throw std::invalid_argument("input tracking: the reference must be nu x N");
  }
  reference_ = reference;
}

double InputTrackingTerm::objective(const NlpPoint& at) const {
  double f = 0.0;
  for (int k = 0; k < layout_.horizon; ++k) {
    error_ = at.input(k) - reference_.col(k);
    weighted_.noalias() = weight_ * error_;
    f += error_.dot(weighted_);
  }
  return f;
}

void InputTrackingTerm::addObjectiveGradient(const NlpPoint& at,
                                             Eigen::Ref<Eigen::VectorXd> gradient) const {
  for (int k = 0; k < layout_.horizon; ++k) {
    error_ = at.input(k) - reference_.col(k);
    gradient.segment(layout_.inputOffset(k), layout_.inputs).noalias() += 2.0 * weight_ * error_;
  }
}

void InputTrackingTerm::hessianStructure(SparseEntries* entries) const {
  for (int k = 0; k < layout_.horizon; ++k) addLowerTriangle(layout_.inputOffset(k), layout_.inputs, entries);
}

void InputTrackingTerm::hessianValues(const NlpPoint&, double objective_factor,
                                      const Eigen::Ref<const Eigen::VectorXd>&,
                                      double* values) const {
  block_ = (2.0 * objective_factor) * weight_;
  for (int k = 0; k < layout_.horizon; ++k) values = writeLowerTriangle(block_, values);
}

}  // namespace dnmpc
