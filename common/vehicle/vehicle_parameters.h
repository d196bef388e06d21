// A vehicle model's parameters: each with its key, unit, default, accepted range and meaning,
// in one table per model, from which validation, error messages and `dnmpc-scenario models`
// are derived.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace dnmpc {

struct ParameterSpec {
  std::string key;       // as written in a scenario's vehicle: block, unit in the name
  std::string unit;      // e.g. "m/s"
  double default_value = 0.0;
  double lower = -std::numeric_limits<double>::infinity();  // accepted: lower < or <= value
  bool lower_open = false;                                  // true: value > lower
  double upper = std::numeric_limits<double>::infinity();   // accepted: value <= upper
  std::string meaning;   // one line
};

// Bad user input for a vehicle (an unknown model or parameter, a value out of range): the
// message names the key, the value and what is accepted.
class VehicleModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// "> 0", ">= 0", "in (0, 1.5]", "<= 10": the accepted range of a parameter, as error messages
// and listings print it.
std::string acceptedRange(const ParameterSpec& spec);

// Values by key, in the table's order; starts at the defaults.
class ParameterValues {
 public:
  explicit ParameterValues(std::vector<ParameterSpec> specs);

  // Throws VehicleModelError for an unknown key (naming the accepted keys) or a value outside
  // the key's range (naming the range).
  void set(const std::string& key, double value);
  // The value of a key of the table; an unknown key is a developer's error (std::logic_error).
  double get(const std::string& key) const;

  const std::vector<ParameterSpec>& specs() const { return specs_; }
  const std::vector<double>& values() const { return values_; }

 private:
  int indexOf(const std::string& key) const;  // -1 when unknown

  std::vector<ParameterSpec> specs_;
  std::vector<double> values_;
};

}  // namespace dnmpc
