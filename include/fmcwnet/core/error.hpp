#pragma once
// One error policy for the whole library: invalid input throws fmcwnet::InvalidInput (a
// std::invalid_argument, so pybind11 turns it into ValueError) with a one-line message that names
// the field (and row, where there is one). Use FMCWNET_REQUIRE at every public entry point.

#include <sstream>
#include <stdexcept>
#include <string>

namespace fmcwnet {

class InvalidInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {
[[noreturn]] inline void throw_invalid(const std::string& message) { throw InvalidInput(message); }
}  // namespace detail

}  // namespace fmcwnet

// FMCWNET_REQUIRE(cond, "field " << name << " must be positive, got " << value);
#define FMCWNET_REQUIRE(cond, message)                  \
  do {                                                  \
    if (!(cond)) {                                      \
      std::ostringstream fmcwnet_require_stream_;       \
      fmcwnet_require_stream_ << message;               \
      ::fmcwnet::detail::throw_invalid(fmcwnet_require_stream_.str()); \
    }                                                   \
  } while (false)
