#include "undulate/io/task_runner.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"
#include "undulate/io/bytes.hpp"

namespace undulate::io {
namespace {

TEST(Bytes, RoundTripNumbersBitForBitAndText) {
  ByteWriter out;
  out.number(0.1);
  out.number(std::numeric_limits<double>::quiet_NaN());
  out.count(42);
  out.text(std::string("a\0b\tc\n", 6));
  const std::string record = out.take();
  ByteReader in(record);
  EXPECT_EQ(in.number(), 0.1);
  EXPECT_TRUE(std::isnan(in.number()));
  EXPECT_EQ(in.count(), 42u);
  EXPECT_EQ(in.text(), std::string("a\0b\tc\n", 6));
  in.finish();
  ByteReader short_record(std::string_view(record).substr(0, 12));
  short_record.number();
  EXPECT_THROW(short_record.number(), ComputationError);
}

// Any one byte changed, anywhere (the 32-byte blocks, the tail), or one byte more, changes the
// digest; the same bytes give the same one.
TEST(Bytes, DigestChangesWithEveryByte) {
  std::string text;
  for (int i = 0; i < 203; ++i) text += static_cast<char>('a' + (i * 7) % 26);
  const std::string original = digest(text);
  EXPECT_EQ(digest(std::string(text)), original);
  EXPECT_EQ(original.size(), 16u);
  for (std::size_t i = 0; i < text.size(); ++i) {
    std::string edited = text;
    edited[i] = static_cast<char>(edited[i] ^ 1);
    EXPECT_NE(digest(edited), original) << i;
  }
  EXPECT_NE(digest(text + '\0'), original);
  EXPECT_NE(digest(""), digest(std::string(1, '\0')));
  // In pieces of any sizes, the digest of the whole.
  for (const std::size_t piece : {1, 5, 31, 32, 33, 100}) {
    Digest pieces;
    for (std::size_t i = 0; i < text.size(); i += piece) pieces.update(text.substr(i, piece));
    EXPECT_EQ(pieces.hex(), original) << piece;
  }
}

TEST(LocalTasks, DeliversEveryTaskNotSkippedOnce) {
  std::map<std::size_t, std::string> results;
  local_tasks().run(
      6, {false, true, false, false, true, false},
      [](std::size_t i) { return std::to_string(i * i); },
      [&](std::size_t i, std::string r) { EXPECT_TRUE(results.emplace(i, r).second); });
  EXPECT_EQ(results, (std::map<std::size_t, std::string>{{0, "0"}, {2, "4"}, {3, "9"}, {5, "25"}}));
}

TEST(LocalTasks, AnExceptionFromEvaluateOrDeliverStopsTheRunAndIsRethrown) {
  const auto evaluate = [](std::size_t i) -> std::string {
    if (i == 3) throw std::runtime_error("task 3");
    return "";
  };
  EXPECT_THROW(local_tasks().run(8, {}, evaluate, [](std::size_t, std::string) {}),
               std::runtime_error);
  EXPECT_THROW(local_tasks().run(
                   8, {}, [](std::size_t) { return std::string(); },
                   [](std::size_t, std::string) { throw InputError("cancelled"); }),
               InputError);
}

}  // namespace
}  // namespace undulate::io
