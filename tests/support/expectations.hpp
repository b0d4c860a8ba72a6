#pragma once

#include <iostream>
#include <string>

namespace undulate::testing {

/// Expectations of a test program that runs without GoogleTest (under mpirun, or linked as the
/// executable is): each one that fails is printed as "FAIL what" and counted.
class Expectations {
 public:
  void operator()(bool condition, const std::string& what) {
    if (condition) return;
    std::cerr << "FAIL " << what << '\n';
    ++failures_;
  }
  int failures() const { return failures_; }

 private:
  int failures_ = 0;
};

}  // namespace undulate::testing
