// The one error type for bad input at start-up (a broken URDF, a bad config, an out-of-range
// value). Its message names the file and what is wrong, so a caller prints it and exits.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace pronk {

class InputError : public std::runtime_error {
 public:
  InputError(std::string_view source, std::string_view what)
      : std::runtime_error(std::string(source) + ": " + std::string(what)) {}
};

}  // namespace pronk
