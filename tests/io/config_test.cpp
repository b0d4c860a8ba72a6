#include "undulate/io/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "undulate/core/error.hpp"

namespace undulate::io {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Config, ReadsTypedValuesAndRecordsDefaults) {
  auto doc = ConfigDocument::parse("[body]\nelements = 32\nxi = 0.5\n", "m.toml");
  const auto root = ConfigTable::root(doc);
  const auto body = root.table("body");
  EXPECT_EQ(body.integer("elements", 64, 2, 1000), 32);
  EXPECT_DOUBLE_EQ(body.number("xi", 1.0), 0.5);
  EXPECT_DOUBLE_EQ(body.number("absent", 7.0), 7.0);
  body.finish();
  EXPECT_EQ(doc.resolved()["body"]["elements"], 32);
  EXPECT_EQ(doc.resolved()["body"]["absent"], 7.0);
}

TEST(Config, UnknownKeyNamesPathAndLine) {
  auto doc = ConfigDocument::parse("[body]\nelements = 32\nelemnts = 3\n", "m.toml");
  const auto body = ConfigTable::root(doc).table("body");
  body.integer("elements", 64, 2, 1000);
  EXPECT_EQ(error_of([&] { body.finish(); }), "m.toml:3: body.elemnts: unknown key");
}

TEST(Config, WrongTypeAndOutOfRange) {
  auto doc = ConfigDocument::parse("a = \"x\"\nb = -1.0\nc = 1.5\n", "m.toml");
  const auto root = ConfigTable::root(doc);
  EXPECT_EQ(error_of([&] { root.number("a", 0.0); }),
            "m.toml:1: a: expected a number, got a string");
  EXPECT_EQ(error_of([&] { root.number("b", 1.0, Bounds::positive()); }),
            "m.toml:2: b: must be > 0, got -1");
  EXPECT_EQ(error_of([&] { root.integer("c", 1, 0, 9); }),
            "m.toml:3: c: expected an integer, got a number");
}

TEST(Config, SyntaxErrorNamesLine) {
  EXPECT_THAT(error_of([] { ConfigDocument::parse("a = 1\n[body\nx = 2\n", "bad.toml"); }),
              HasSubstr("bad.toml:2: TOML syntax error"));
}

// Non-ASCII code points where toml++ 3.3.0 asks whether a character is whitespace (its upstream
// issues 190 and 295; io/CMakeLists.txt): parsed, or refused with a line, as any other text.
TEST(Config, NonAsciiTextWhereTomlLooksForWhitespace) {
  auto doc = ConfigDocument::parse("s = \"\"\"\\\n\xc2\xa7\"\"\"\n", "m.toml");  // U+00A7
  EXPECT_EQ(error_of([&] { ConfigTable::root(doc).finish(); }), "m.toml:1: s: unknown key");
  EXPECT_THAT(error_of([] { ConfigDocument::parse("\xcc\xaa", "m.toml"); }),
              HasSubstr("m.toml:1: TOML syntax error"));
  EXPECT_THAT(error_of([] { ConfigDocument::parse("a\xc2\xa7 = 1\n", "m.toml"); }),
              HasSubstr("m.toml:1: TOML syntax error"));
}

TEST(Config, SetOverridesCreateTablesAndAcceptBareStrings) {
  auto doc = ConfigDocument::parse("[substrate]\nlaw = \"viscous\"\n", "m.toml");
  doc.set("substrate.law=granular");
  doc.set("substrate.c_s = 0.3");
  doc.set("solver.tolerance=1e-9");
  const auto root = ConfigTable::root(doc);
  const auto substrate = root.table("substrate");
  EXPECT_EQ(substrate.string("law", "", {"viscous", "granular"}), "granular");
  EXPECT_DOUBLE_EQ(substrate.number("c_s", 0.5), 0.3);
  EXPECT_DOUBLE_EQ(root.table("solver").number("tolerance", 1.0), 1e-9);
}

TEST(Config, OverrideErrorsNameTheOverride) {
  auto doc = ConfigDocument::parse("", "m.toml");
  doc.set("body.elements=-3");
  const auto body = ConfigTable::root(doc).table("body");
  EXPECT_EQ(error_of([&] { body.integer("elements", 64, 2, 100); }),
            "override body.elements=-3: body.elements: must be >= 2 and <= 100, got -3");
  EXPECT_EQ(body.where("elements"), "override body.elements=-3: body.elements");
  // The library names overrides, never the CLI's --set (the CLI renames its own).
  EXPECT_EQ(error_of([&] { doc.set("noequals"); }), "override noequals: expected key.path=value");
  EXPECT_EQ(error_of([&] { doc.set(".x=1"); }), "override .x=1: empty key in the key path");
  EXPECT_EQ(error_of([&] { doc.set("body.elements="); }), "override body.elements=: missing value");
  EXPECT_EQ(error_of([&] { doc.set("body.elements.n=1"); }),
            "override body.elements.n=1: elements is not a table");
}

TEST(Config, UnknownStringValueListsChoices) {
  auto doc = ConfigDocument::parse("law = \"mud\"\n", "m.toml");
  EXPECT_EQ(error_of([&] {
              ConfigTable::root(doc).string("law", "viscous", {"viscous", "coulomb"});
            }),
            "m.toml:1: law: unknown value \"mud\" (expected one of: viscous, coulomb)");
}

TEST(Config, ArraysOfTablesAndMatrices) {
  auto doc = ConfigDocument::parse(
      "m = [[1, 2], [3, 4]]\n[[modes]]\nkind = \"sin\"\n[[modes]]\nkind = \"cos\"\n", "m.toml");
  const auto root = ConfigTable::root(doc);
  const auto modes = root.tables("modes");
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_EQ(modes[1].string("kind", "", {}), "cos");
  const auto m = root.matrix("m");
  EXPECT_EQ(m[1][0], 3.0);
  EXPECT_EQ(doc.resolved()["modes"][1]["kind"], "cos");
}

}  // namespace
}  // namespace undulate::io
