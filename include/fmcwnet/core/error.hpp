#pragma once
// One error policy for the whole library: invalid input throws fmcwnet::InvalidInput (a
// std::invalid_argument). It carries structured fields -- the source ("plots", "sites",
// "options", "cube", ...), the 0-based index (row) within it, the field name -- beside the
// reason, so callers (the Python layer adds file names and CSV rows) never parse the message.
// what() is one line: "SOURCE: index I, field 'F': REASON" (parts that are unset are left out).
//
//   FMCWNET_REQUIRE(cond, "must be positive, got " << value);                  // reason only
//   FMCWNET_REQUIRE_AT(cond, "plots", k, "range_m", "must be > 0, got " << r); // structured

#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace fmcwnet {

class InvalidInput : public std::invalid_argument {
 public:
  static constexpr std::ptrdiff_t kNoIndex = -1;

  explicit InvalidInput(const std::string& reason)
      : std::invalid_argument(reason), reason_(reason) {}
  InvalidInput(std::string reason, std::string source, std::ptrdiff_t index, std::string field)
      : std::invalid_argument(compose(reason, source, index, field)),
        reason_(std::move(reason)),
        source_(std::move(source)),
        field_(std::move(field)),
        index_(index) {}

  const std::string& reason() const noexcept { return reason_; }  // what is wrong
  const std::string& source() const noexcept { return source_; }  // "" = not named
  const std::string& field() const noexcept { return field_; }    // "" = not named
  std::ptrdiff_t index() const noexcept { return index_; }        // kNoIndex = none

  static std::string compose(const std::string& reason, const std::string& source,
                             std::ptrdiff_t index, const std::string& field) {
    std::string where;
    if (index != kNoIndex) where = "index " + std::to_string(index);
    if (!field.empty()) where += (where.empty() ? "" : ", ") + ("field '" + field + "'");
    std::string text = where.empty() ? reason : where + ": " + reason;
    return source.empty() ? text : source + ": " + text;
  }

 private:
  std::string reason_, source_, field_;
  std::ptrdiff_t index_ = kNoIndex;
};

namespace detail {
[[noreturn]] inline void throw_invalid(const std::string& message) { throw InvalidInput(message); }
[[noreturn]] inline void throw_invalid_at(const std::string& message, std::string source,
                                          std::ptrdiff_t index, std::string field) {
  throw InvalidInput(message, std::move(source), index, std::move(field));
}
}  // namespace detail

}  // namespace fmcwnet

// FMCWNET_REQUIRE(cond, "field " << name << " must be positive, got " << value);
#define FMCWNET_REQUIRE(cond, message)                                 \
  do {                                                                 \
    if (!(cond)) {                                                     \
      std::ostringstream fmcwnet_require_stream_;                      \
      fmcwnet_require_stream_ << message;                              \
      ::fmcwnet::detail::throw_invalid(fmcwnet_require_stream_.str()); \
    }                                                                  \
  } while (false)

// FMCWNET_REQUIRE_AT(cond, "plots", k, "range_m", "must be > 0, got " << r): index is 0-based
// (InvalidInput::kNoIndex for none), source/field "" when not named.
#define FMCWNET_REQUIRE_AT(cond, source, index, field, message)                             \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::ostringstream fmcwnet_require_stream_;                                           \
      fmcwnet_require_stream_ << message;                                                   \
      ::fmcwnet::detail::throw_invalid_at(fmcwnet_require_stream_.str(), (source),          \
                                          static_cast<std::ptrdiff_t>(index), (field));     \
    }                                                                                       \
  } while (false)
