// The DDS layer's exception: Fast DDS refused to create or configure an entity. Bad options
// from a user (domain id, profile file) throw std::invalid_argument instead.
#pragma once

#include <stdexcept>
#include <string>

namespace dnmpc {

class DdsError : public std::runtime_error {
 public:
  explicit DdsError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace dnmpc
