#include "common/vehicle/vehicle_parameters.h"

#include <cmath>
#include <sstream>

namespace dnmpc {
namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

bool accepts(const ParameterSpec& spec, double value) {
  if (!std::isfinite(value)) return false;
  const bool above = spec.lower_open ? value > spec.lower : value >= spec.lower;
  return above && value <= spec.upper;
}

}  // namespace

std::string acceptedRange(const ParameterSpec& spec) {
  const bool has_lower = std::isfinite(spec.lower);
  const bool has_upper = std::isfinite(spec.upper);
  if (has_lower && has_upper) {
    return std::string("in ") + (spec.lower_open ? "(" : "[") + number(spec.lower) + ", " +
           number(spec.upper) + "]";
  }
  if (has_lower) return std::string(spec.lower_open ? "> " : ">= ") + number(spec.lower);
  if (has_upper) return "<= " + number(spec.upper);
  return "any finite number";
}

ParameterValues::ParameterValues(std::vector<ParameterSpec> specs) : specs_(std::move(specs)) {
  values_.reserve(specs_.size());
  for (const ParameterSpec& spec : specs_) {
    if (!accepts(spec, spec.default_value)) {
      throw std::logic_error("vehicle parameter " + spec.key + ": default " +
                             number(spec.default_value) + " is not " + acceptedRange(spec));
    }
    values_.push_back(spec.default_value);
  }
}

int ParameterValues::indexOf(const std::string& key) const {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].key == key) return static_cast<int>(i);
  }
  return -1;
}

void ParameterValues::set(const std::string& key, double value) {
  const int index = indexOf(key);
  if (index < 0) {
    std::string accepted;
    for (const ParameterSpec& spec : specs_) accepted += (accepted.empty() ? "" : ", ") + spec.key;
    throw VehicleModelError(key + ": unknown parameter; expected one of " + accepted);
  }
  const ParameterSpec& spec = specs_[static_cast<std::size_t>(index)];
  if (!accepts(spec, value)) {
    throw VehicleModelError(key + ": expected a number " + acceptedRange(spec) + " [" +
                            spec.unit + "], found " + number(value));
  }
  values_[static_cast<std::size_t>(index)] = value;
}

double ParameterValues::get(const std::string& key) const {
  const int index = indexOf(key);
  if (index < 0) throw std::logic_error("ParameterValues::get: no parameter " + key);
  return values_[static_cast<std::size_t>(index)];
}

}  // namespace dnmpc
