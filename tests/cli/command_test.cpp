#include "undulate/cli/command.hpp"

#include <omp.h>

#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace undulate::cli {
namespace {

// The command's own steps on the calling thread; beside them, on another thread, the rest.
TEST(RunBeside, RunsTheWorkHereAndTheOtherBesideIt) {
  if (omp_get_max_threads() < 2) GTEST_SKIP() << "one thread";
  const auto caller = std::this_thread::get_id();
  std::thread::id work_on, beside_on;
  run_beside([&] { work_on = std::this_thread::get_id(); },
             [&] { beside_on = std::this_thread::get_id(); });
  EXPECT_EQ(work_on, caller);
  EXPECT_NE(beside_on, caller);
  EXPECT_NE(beside_on, std::thread::id());
}

// A team of one thread: both, the work first, on the calling thread.
TEST(RunBeside, OnOneThreadRunsBothInTurn) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto caller = std::this_thread::get_id();
  std::string order;
  bool beside_here = false;
  run_beside([&] { order += "work "; },
             [&] {
               order += "beside";
               beside_here = std::this_thread::get_id() == caller;
             });
  omp_set_num_threads(threads);
  EXPECT_EQ(order, "work beside");
  EXPECT_TRUE(beside_here);
}

// Both ends reached; the work's exception before the other's.
TEST(RunBeside, RethrowsTheWorksExceptionFirst) {
  bool beside_ran = false;
  try {
    run_beside([] { throw std::runtime_error("work"); },
               [&] {
                 beside_ran = true;
                 throw std::logic_error("beside");
               });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "work");
  }
  EXPECT_TRUE(beside_ran);
  try {
    run_beside([] {}, [] { throw std::logic_error("beside"); });
    ADD_FAILURE() << "no exception";
  } catch (const std::logic_error& error) {
    EXPECT_STREQ(error.what(), "beside");
  }
}

}  // namespace
}  // namespace undulate::cli
