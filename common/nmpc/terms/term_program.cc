#include "common/nmpc/terms/term_program.h"

#include <map>
#include <stdexcept>
#include <string>

namespace dnmpc {
namespace {
constexpr double kInfinity = 1e20;
}

TermProgram::TermProgram(const StageLayout& layout) : layout_(layout) { setTerms({}); }

void TermProgram::setTerms(const std::vector<NlpTerm*>& terms) {
  terms_ = terms;
  int variables = layout_.stageVariables();
  int rows = 0;
  for (NlpTerm* term : terms_) {
    term->place(variables, rows);
    variables += term->variableCount();
    rows += term->rowCount();
  }
  dimensions_.variables = variables;
  dimensions_.constraints = rows;

  jacobian_.clear();
  jacobian_count_.clear();
  for (const NlpTerm* term : terms_) {
    const std::size_t before = jacobian_.size();
    term->jacobianStructure(&jacobian_);
    jacobian_count_.push_back(static_cast<int>(jacobian_.size() - before));
    for (std::size_t i = before; i < jacobian_.size(); ++i) {
      const auto [row, column] = jacobian_[i];
      if (row < term->firstRow() || row >= term->firstRow() + term->rowCount() || column < 0 ||
          column >= variables) {
        throw std::logic_error(std::string("TermProgram: term ") + term->name() +
                               " lists a Jacobian entry outside its rows or the variables");
      }
    }
  }
  dimensions_.jacobian_nonzeros = static_cast<int>(jacobian_.size());

  std::map<std::pair<int, int>, int> merged;
  hessian_.clear();
  hessian_slot_.assign(terms_.size(), {});
  std::size_t largest = 0;
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    SparseEntries entries;
    terms_[t]->hessianStructure(&entries);
    largest = std::max(largest, entries.size());
    for (const auto& entry : entries) {
      if (entry.first < entry.second || entry.second < 0 || entry.first >= variables) {
        throw std::logic_error(std::string("TermProgram: term ") + terms_[t]->name() +
                               " lists a Hessian entry outside the lower triangle");
      }
      const auto [it, inserted] = merged.emplace(entry, static_cast<int>(hessian_.size()));
      if (inserted) hessian_.push_back(entry);
      hessian_slot_[t].push_back(it->second);
    }
  }
  scratch_.assign(largest, 0.0);
  dimensions_.hessian_nonzeros = static_cast<int>(hessian_.size());
  start_.setZero(variables);
  initial_state_.setZero(layout_.states);
}

void TermProgram::setStart(const Eigen::VectorXd& initial_state,
                           const Eigen::VectorXd& stage_start) {
  if (initial_state.size() != layout_.states || stage_start.size() != layout_.stageVariables()) {
    throw std::invalid_argument("TermProgram::setStart: expected x_0 of " +
                                std::to_string(layout_.states) + " and " +
                                std::to_string(layout_.stageVariables()) + " stage values");
  }
  initial_state_ = initial_state;
  start_.head(layout_.stageVariables()) = stage_start;
  const NlpPoint at = point(start_);
  for (const NlpTerm* term : terms_) {
    if (term->variableCount() == 0) continue;
    Eigen::VectorXd own(term->variableCount());
    term->startingPoint(at, own);
    start_.segment(term->firstVariable(), term->variableCount()) = own;
  }
}

void TermProgram::bounds(Eigen::Ref<Eigen::VectorXd> variable_lower,
                         Eigen::Ref<Eigen::VectorXd> variable_upper,
                         Eigen::Ref<Eigen::VectorXd> constraint_lower,
                         Eigen::Ref<Eigen::VectorXd> constraint_upper) const {
  variable_lower.setConstant(-kInfinity);
  variable_upper.setConstant(kInfinity);
  constraint_lower.setConstant(-kInfinity);
  constraint_upper.setConstant(kInfinity);
  for (const NlpTerm* term : terms_) {
    term->bounds(variable_lower, variable_upper, constraint_lower, constraint_upper);
  }
  // Infinite bounds as the solver's infinity.
  variable_lower = variable_lower.cwiseMax(-kInfinity);
  variable_upper = variable_upper.cwiseMin(kInfinity);
  constraint_lower = constraint_lower.cwiseMax(-kInfinity);
  constraint_upper = constraint_upper.cwiseMin(kInfinity);
}

double TermProgram::objective(const Eigen::Ref<const Eigen::VectorXd>& z) {
  const NlpPoint at = point(z);
  double f = 0.0;
  for (const NlpTerm* term : terms_) f += term->objective(at);
  return f;
}

void TermProgram::objectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                                    Eigen::Ref<Eigen::VectorXd> gradient) {
  gradient.setZero();
  const NlpPoint at = point(z);
  for (const NlpTerm* term : terms_) term->addObjectiveGradient(at, gradient);
}

void TermProgram::constraints(const Eigen::Ref<const Eigen::VectorXd>& z,
                              Eigen::Ref<Eigen::VectorXd> g) {
  const NlpPoint at = point(z);
  for (const NlpTerm* term : terms_) {
    if (term->rowCount() > 0) term->constraints(at, g.segment(term->firstRow(), term->rowCount()));
  }
}

void TermProgram::jacobianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                                    Eigen::Ref<Eigen::VectorXi> columns) const {
  for (std::size_t i = 0; i < jacobian_.size(); ++i) {
    rows(static_cast<Eigen::Index>(i)) = jacobian_[i].first;
    columns(static_cast<Eigen::Index>(i)) = jacobian_[i].second;
  }
}

void TermProgram::jacobianValues(const Eigen::Ref<const Eigen::VectorXd>& z,
                                 Eigen::Ref<Eigen::VectorXd> values) {
  const NlpPoint at = point(z);
  double* next = values.data();
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    terms_[t]->jacobianValues(at, next);
    next += jacobian_count_[t];
  }
}

void TermProgram::hessianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                                   Eigen::Ref<Eigen::VectorXi> columns) const {
  for (std::size_t i = 0; i < hessian_.size(); ++i) {
    rows(static_cast<Eigen::Index>(i)) = hessian_[i].first;
    columns(static_cast<Eigen::Index>(i)) = hessian_[i].second;
  }
}

void TermProgram::hessianValues(const Eigen::Ref<const Eigen::VectorXd>& z,
                                double objective_factor,
                                const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                                Eigen::Ref<Eigen::VectorXd> values) {
  values.setZero();
  const NlpPoint at = point(z);
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    const NlpTerm* term = terms_[t];
    const std::vector<int>& slots = hessian_slot_[t];
    if (slots.empty()) continue;
    term->hessianValues(at, objective_factor,
                        multipliers.segment(term->firstRow(), term->rowCount()), scratch_.data());
    for (std::size_t i = 0; i < slots.size(); ++i) values(slots[i]) += scratch_[i];
  }
}

}  // namespace dnmpc
