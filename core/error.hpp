#pragma once
// The two error tiers of mortise (docs/style.md, rule 7):
// - MORTISE_ASSERT: a debug-only invariant check, for programming errors.
// - MORTISE_CHECK: always on; throws mortise::Error with a message that names the file, key or
// value
//   and what was expected. User input and I/O use this tier; cli/main.cpp prints it and exits
//   non-zero.

#include <cassert>
#include <sstream>
#include <stdexcept>
#include <string>

namespace mortise {

class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace mortise

#define MORTISE_ASSERT(condition) assert(condition)

#define MORTISE_CHECK(condition, message)                                                          \
  do {                                                                                             \
    if (!(condition)) {                                                                            \
      std::ostringstream mortise_check_stream_;                                                    \
      mortise_check_stream_ << message;                                                            \
      throw ::mortise::Error(mortise_check_stream_.str());                                         \
    }                                                                                              \
  } while (false)
