// The documentation of the scenario file's keys. Each key's KeyDoc stands beside it in the
// loader's field table (scenario_yaml.cc), so a key cannot be added without one;
// scenarioKeys() (scenario_yaml.h) lists every key the loader accepts with it, and
// tools/docs renders the list as docs/scenario-format.md.
#pragma once

#include <string>

namespace dnmpc {

// The range validateScenario accepts for a number (for a sequence: each element). The test
// tests/common/settings/scenario_keys_test.cc checks that a value just outside is refused
// naming the key, and one at the bound is not.
struct KeyBound {
  enum class Kind {
    kAny,          // every finite number (the loader refuses .nan and .inf)
    kAbove,        // > low
    kAtLeast,      // >= low
    kWithin,       // [low, high]
    kAboveAtMost,  // (low, high]
  };
  Kind kind = Kind::kAny;
  double low = 0.0;
  double high = 0.0;
};

inline KeyBound anyValue() { return {}; }
inline KeyBound above(double low) { return {KeyBound::Kind::kAbove, low, 0.0}; }
inline KeyBound atLeast(double low) { return {KeyBound::Kind::kAtLeast, low, 0.0}; }
inline KeyBound within(double low, double high) { return {KeyBound::Kind::kWithin, low, high}; }
inline KeyBound aboveAtMost(double low, double high) {
  return {KeyBound::Kind::kAboveAtMost, low, high};
}

// "> 0", ">= 1", "[0, 1]", "(0, 1]"; empty for kAny.
std::string boundText(const KeyBound& bound);

struct KeyDoc {
  std::string unit;     // "m", "s", "N s/m"; empty for a number without a unit
  KeyBound bound;       // the range of a number
  std::string meaning;  // one line
  std::string also;     // what validation checks beyond the bound ("<= horizon.prediction_steps")
  std::string note;     // e.g. where the shipped scenarios do not keep the default, and why

  KeyDoc withAlso(std::string text) const {
    KeyDoc copy = *this;
    copy.also = std::move(text);
    return copy;
  }
  KeyDoc withNote(std::string text) const {
    KeyDoc copy = *this;
    copy.note = std::move(text);
    return copy;
  }
};

inline KeyDoc keyDoc(std::string unit, KeyBound bound, std::string meaning) {
  return KeyDoc{std::move(unit), bound, std::move(meaning), "", ""};
}
inline KeyDoc keyDoc(std::string meaning) { return keyDoc("", anyValue(), std::move(meaning)); }

// One key of the scenario file, as the loader reads it.
struct ScenarioKey {
  std::string path;          // "collision.safety_radius_m"; an agent's "agents[].vehicle.mass_kg"
  std::string type;          // "number", "integer", "true or false", "one of: a, b", "mapping", ...
  std::string default_text;  // YAML text of the default ("5", "[0, 0]", "spatial"); empty for a
                             // mapping (its keys have their own)
  bool is_number = false;    // a number or a sequence of numbers: the bound applies
  bool is_integer = false;
  KeyDoc doc;
};

}  // namespace dnmpc
