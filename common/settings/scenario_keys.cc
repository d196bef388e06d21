#include "common/settings/scenario_keys.h"

#include <sstream>

namespace dnmpc {
namespace {

std::string numberText(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace

std::string boundText(const KeyBound& bound) {
  switch (bound.kind) {
    case KeyBound::Kind::kAny:
      return "";
    case KeyBound::Kind::kAbove:
      return "> " + numberText(bound.low);
    case KeyBound::Kind::kAtLeast:
      return ">= " + numberText(bound.low);
    case KeyBound::Kind::kWithin:
      return "[" + numberText(bound.low) + ", " + numberText(bound.high) + "]";
    case KeyBound::Kind::kAboveAtMost:
      return "(" + numberText(bound.low) + ", " + numberText(bound.high) + "]";
  }
  return "";
}

}  // namespace dnmpc
