#include "undulate/core/runtime_library.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace undulate {
namespace {

TEST(RuntimeLibrary, OpensALibraryAndFindsItsFunctions) {
  std::string error;
  const auto library = RuntimeLibrary::open("libm.so.6", false, error);
  ASSERT_TRUE(library.has_value()) << error;
  const auto hypotenuse = library->find<double (*)(double, double)>("hypot");
  ASSERT_NE(hypotenuse, nullptr);
  EXPECT_EQ(hypotenuse(3.0, 4.0), 5.0);
  EXPECT_EQ(library->find<void*>("no_such_symbol_in_libm"), nullptr);
}

TEST(RuntimeLibrary, OpensALibraryIntoTheGlobalScopeWhenAsked) {
  // libdl's dlopen is the same for every library: a glibc library this test does not link.
  std::string error;
  EXPECT_EQ(RuntimeLibrary::find_in_process<void*>("_ZGVbN2v_cos"), nullptr);
  ASSERT_TRUE(RuntimeLibrary::open("libmvec.so.1", true, error).has_value()) << error;
  EXPECT_NE(RuntimeLibrary::find_in_process<void*>("_ZGVbN2v_cos"), nullptr);
}

TEST(RuntimeLibrary, SaysWhyALibraryCannotBeOpened) {
  std::string error;
  EXPECT_FALSE(RuntimeLibrary::open("libundulate-no-such-library.so.7", true, error).has_value());
  EXPECT_NE(error.find("libundulate-no-such-library.so.7"), std::string::npos) << error;
}

TEST(RuntimeLibrary, FindsWhatTheProcessAlreadyHas) {
  // The C library is always loaded, in the global scope.
  EXPECT_NE(RuntimeLibrary::find_in_process<void*>("malloc"), nullptr);
  EXPECT_EQ(RuntimeLibrary::find_in_process<void*>("no_such_symbol_anywhere_in_undulate"), nullptr);
}

}  // namespace
}  // namespace undulate
