// The strict YAML reader: every malformed case gives its documented error (file, key, line).
#include "slung/io/yaml_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace slung::io {
namespace {

const char* kDoc =
    "a: 1.5\n"                   // 1
    "n: 3\n"                     // 2
    "flag: true\n"               // 3
    "name: f450\n"               // 4
    "quoted: \"2.0\"\n"          // 5
    "list: [1, 2.5, 3]\n"        // 6
    "sub:\n"                     // 7
    "  x: 2\n"                   // 8
    "  inner: {k: 4}\n"          // 9
    "empty:\n"                   // 10
    "points:\n"                  // 11
    "  - {t: 0, p: [0, 0, 1]}\n"  // 12
    "  - {t: 2, p: [1, 0, 1]}\n"  // 13
    "bad_list: [1, x, 3]\n";     // 14

YamlMap root() { return YamlFile::parse(kDoc, "test.yaml").root(); }

// Expects `f` to throw a YamlError with exactly this what().
template <class F>
void expectError(F&& f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no error, expected: " << what;
  } catch (const YamlError& e) {
    EXPECT_EQ(std::string(e.what()), what);
  }
}

TEST(YamlReader, ReadsTypedValues) {
  const YamlMap r = root();
  EXPECT_DOUBLE_EQ(r.get<double>("a"), 1.5);
  EXPECT_DOUBLE_EQ(r.get<double>("n"), 3.0);  // an integer is a number
  EXPECT_EQ(r.get<int>("n"), 3);
  EXPECT_TRUE(r.get<bool>("flag"));
  EXPECT_EQ(r.get<std::string>("name"), "f450");
  EXPECT_EQ(r.get<std::string>("quoted"), "2.0");
  EXPECT_EQ(r.get<std::vector<double>>("list"), (std::vector<double>{1.0, 2.5, 3.0}));
  EXPECT_EQ(r.map("sub").get<int>("x"), 2);
  EXPECT_EQ(r.map("sub").map("inner").get<int>("k"), 4);
  EXPECT_EQ(r.map("sub").map("inner").path("k"), "sub.inner.k");
  EXPECT_DOUBLE_EQ(r.get<double>("absent", 7.0), 7.0);
  EXPECT_FALSE(r.optionalMap("absent").has_value());
  const auto pts = r.maps("points");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_DOUBLE_EQ(pts[1].get<double>("t"), 2.0);
  EXPECT_EQ(pts[1].path("t"), "points[1].t");
  EXPECT_EQ(r.line("sub"), 7);
  EXPECT_EQ(r.keys().front(), "a");
}

TEST(YamlReader, WrongTypesNameFileKeyAndLine) {
  const YamlMap r = root();
  expectError([&] { r.get<double>("name"); }, "test.yaml:4: name: expected a number, got 'f450'");
  expectError([&] { r.get<double>("quoted"); }, "test.yaml:5: quoted: expected a number, got '2.0'");
  expectError([&] { r.get<int>("a"); }, "test.yaml:1: a: expected an integer, got '1.5'");
  expectError([&] { r.get<bool>("name"); }, "test.yaml:4: name: expected true or false, got 'f450'");
  expectError([&] { r.get<double>("sub"); }, "test.yaml:7: sub: expected a number, got a mapping");
  expectError([&] { r.get<std::string>("list"); }, "test.yaml:6: list: expected a string, got a sequence");
  expectError([&] { r.map("a"); }, "test.yaml:1: a: expected a mapping, got '1.5'");
  expectError([&] { r.maps("sub"); }, "test.yaml:7: sub: expected a sequence of mappings, got a mapping");
  expectError([&] { r.get<std::vector<double>>("bad_list"); },
              "test.yaml:14: bad_list[1]: expected a number, got 'x'");
  expectError([&] { r.map("sub").map("inner").get<double>("k", 0.0), r.map("sub").get<double>("inner"); },
              "test.yaml:9: sub.inner: expected a number, got a mapping");
  // Optional keys still type-check when present.
  expectError([&] { r.get<double>("name", 1.0); }, "test.yaml:4: name: expected a number, got 'f450'");
}

TEST(YamlReader, MissingKeysAndValues) {
  const YamlMap r = root();
  expectError([&] { r.get<double>("mass"); }, "test.yaml:1: mass: missing required key");
  expectError([&] { r.map("sub").get<double>("y"); }, "test.yaml:7: sub.y: missing required key");
  expectError([&] { r.get<double>("empty"); }, "test.yaml:10: empty: missing value");
}

TEST(YamlReader, UnknownAndDuplicateKeys) {
  const YamlMap sub = root().map("sub");
  expectError([&] { sub.allowOnly({"x"}); }, "test.yaml:9: sub.inner: unknown key (allowed: x)");
  EXPECT_NO_THROW(sub.allowOnly({"x", "inner"}));
  const YamlMap dup = YamlFile::parse("a: 1\nb: 2\na: 3\n", "dup.yaml").root();
  expectError([&] { dup.allowOnly({"a", "b"}); }, "dup.yaml:3: a: duplicate key");
}

TEST(YamlReader, KindAndYamlTextOfAValue) {
  const YamlMap r = root();
  EXPECT_EQ(r.kind("a"), YamlMap::Kind::Scalar);
  EXPECT_EQ(r.kind("list"), YamlMap::Kind::Sequence);
  EXPECT_EQ(r.kind("sub"), YamlMap::Kind::Map);
  EXPECT_EQ(r.kind("empty"), YamlMap::Kind::Null);
  expectError([&] { r.kind("nothing"); }, "test.yaml:1: nothing: missing required key");
  // The text parses back to the same values, with a quoted string still a string.
  EXPECT_EQ(r.yaml("list"), "[1, 2.5, 3]");
  const YamlMap again = YamlFile::parse("sub: " + r.yaml("sub") + "\nq: " + r.yaml("quoted") + "\n", "again.yaml").root();
  EXPECT_EQ(again.map("sub").map("inner").get<int>("k"), 4);
  EXPECT_EQ(again.map("sub").get<double>("x"), 2.0);
  expectError([&] { again.get<double>("q"); }, "again.yaml:2: q: expected a number, got '2.0'");
  expectError([&] { r.yaml("nothing"); }, "test.yaml:1: nothing: missing required key");
}

TEST(YamlReader, SyntaxErrorsFilesAndRoots) {
  try {
    YamlFile::parse("a: 1\nb: [1, 2\nc: 3\n", "syntax.yaml");
    ADD_FAILURE() << "no error";
  } catch (const YamlError& e) {
    EXPECT_EQ(e.file(), "syntax.yaml");
    EXPECT_GT(e.line(), 1);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("YAML syntax error"));
  }
  expectError([] { YamlFile::parse("- 1\n- 2\n", "list.yaml"); },
              "list.yaml:1: expected a mapping at the top level, got a sequence");
  expectError([] { YamlFile::parse("", "empty.yaml"); },
              "empty.yaml: expected a mapping at the top level, got nothing");
  expectError([] { YamlFile::load("/nonexistent/vehicle.yaml"); }, "/nonexistent/vehicle.yaml: cannot open file");
  const YamlMap r = root();
  expectError([&] { r.fail("a", "must be < 1"); }, "test.yaml:1: a: must be < 1");
}

}  // namespace
}  // namespace slung::io
