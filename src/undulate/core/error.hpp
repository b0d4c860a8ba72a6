#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace undulate {

/// Bad user input: a malformed file, an unknown key, an impossible parameter.
/// The message is one line naming the file, the line or frame, and the field. CLI exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A computation that could not be completed, e.g. a solve that did not converge. CLI exit code 1.
class ComputationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A number for a message, compact at any magnitude ("0.25", "1e+308", "-3.5e-07", "nan", "inf"),
/// never std::to_string's 300 digits of a large double: the shortest form that reads back as the
/// value where that has at most 10 digits (so 8.0000001 is not shown as its bound 8), else 6
/// significant digits.
std::string format_number(double value);

/// Runs `work` and returns what it threw, or null: for work on an OpenMP thread, whose exceptions
/// must not leave its region (the caller rethrows them once the threads have joined).
template <class Work>
std::exception_ptr failure_of(Work&& work) noexcept {
  try {
    std::forward<Work>(work)();
  } catch (...) {
    return std::current_exception();
  }
  return nullptr;
}

[[noreturn]] void assertion_failed(const char* condition, const char* file, int line,
                                   const std::string& message);

}  // namespace undulate

/// Internal invariant check; active in every build type (never compiled out by NDEBUG).
#define UNDULATE_ASSERT(condition, message)                                    \
  do {                                                                         \
    if (!(condition)) {                                                        \
      ::undulate::assertion_failed(#condition, __FILE__, __LINE__, (message)); \
    }                                                                          \
  } while (false)
