// The strict TOML toolkit: every problem of a file is reported together, each with file:line,
// the dotted key and what to do.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "silosense/io/toml_reader.h"

namespace io = silosense::io;
using ::testing::HasSubstr;

namespace {
// Reads a small schema: [run] duration_s > 0, time_step_s number or "auto", model choice,
// [[particle]] with radius > 0 and position; [material.NAME] with density > 0.
io::Problems read_all(const std::string& text) {
  auto doc = io::parse_toml_text(text, "case.toml");
  io::Problems problems;
  io::TableReader root(doc.root, doc.path, "", problems);
  if (auto run = root.table("run")) {
    run->required_number("duration_s", io::Range::positive(), "s");
    run->number_or_word("time_step_s", io::Range::positive(), {"auto"});
    run->choice("contact_model", "linear", {"linear", "hertz_mindlin"});
    run->integer("threads", 1, 1, 256);
    run->vec3("gravity");
    run->finish();
  }
  for (auto& p : root.array_of_tables("particle")) {
    p.required_number("radius", io::Range::positive(), "m");
    p.vec3("position");
    p.finish();
  }
  for (auto& [name, m] : root.named_tables("material")) {
    m.required_number("density", io::Range::positive(), "kg/m3");
    m.number("friction", 0.5, io::Range::non_negative());
    m.finish();
  }
  root.finish();
  return problems;
}

std::string all(const io::Problems& p) {
  std::string out;
  for (const auto& l : p.lines()) out += l + "\n";
  return out;
}
}  // namespace

TEST(TomlReader, ValidFileHasNoProblems) {
  auto p = read_all(
      "[run]\nduration_s = 1.5\ntime_step_s = \"auto\"\nthreads = 2\ngravity = [0, 0, -9.81]\n"
      "[[particle]]\nradius = 0.01\nposition = [0, 0, 0.1]\n"
      "[material.corn]\ndensity = 820\nfriction = 0.3\n");
  EXPECT_TRUE(p.empty()) << all(p);
}

TEST(TomlReader, UnknownKeyNamesLineAndClosestKey) {
  auto p = read_all("[run]\nduration_s = 1\nduraton_s = 2\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0], HasSubstr("case.toml:3: unknown key 'run.duraton_s'"));
  EXPECT_THAT(p.lines()[0], HasSubstr("did you mean 'duration_s'?"));
}

TEST(TomlReader, UnknownTopLevelTable) {
  auto p = read_all("[runn]\nduration_s = 1\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0], HasSubstr("unknown key 'runn' (did you mean 'run'?)"));
}

TEST(TomlReader, OutOfRangeNamesKeyValueAndRange) {
  auto p = read_all("[run]\nduration_s = -1\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0],
              HasSubstr("case.toml:2: 'run.duration_s': value -1 s is out of range; allowed: > 0"));
}

TEST(TomlReader, WrongTypeIsNamed) {
  auto p = read_all("[run]\nduration_s = \"long\"\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0], HasSubstr("'run.duration_s': expected a number, found a string"));
}

TEST(TomlReader, MissingRequiredKeySaysWhereToAddIt) {
  auto p = read_all("[run]\nthreads = 1\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0],
              HasSubstr("missing key 'run.duration_s' (a number > 0, s); add it to [run]"));
}

TEST(TomlReader, BadChoiceListsAllowedValues) {
  auto p = read_all("[run]\nduration_s = 1\ncontact_model = \"hertz\"\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0], HasSubstr("unknown value \"hertz\""));
  EXPECT_THAT(p.lines()[0], HasSubstr("allowed: linear, hertz_mindlin"));
}

TEST(TomlReader, WordWhereNumberExpected) {
  auto p = read_all("[run]\nduration_s = 1\ntime_step_s = \"fast\"\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0],
              HasSubstr("\"fast\" is not allowed; give a number > 0 or one of: auto"));
}

TEST(TomlReader, IntegerRange) {
  auto p = read_all("[run]\nduration_s = 1\nthreads = 0\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0],
              HasSubstr("'run.threads': value 0 is out of range; allowed: integers in [1, 256]"));
}

TEST(TomlReader, Vec3NeedsThreeNumbers) {
  auto p = read_all("[run]\nduration_s = 1\ngravity = [0, -9.81]\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0], HasSubstr("'run.gravity': expected an array of 3 numbers"));
}

TEST(TomlReader, ArrayOfTablesElementsAreIndexed) {
  auto p = read_all("[[particle]]\nradius = 0.01\n[[particle]]\nradius = 0\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0],
              HasSubstr("case.toml:4: 'particle[1].radius': value 0 m is out of range"));
}

TEST(TomlReader, NamedTablesCarryTheirName) {
  auto p = read_all("[material.corn]\ndensity = 820\nfrictoin = 0.3\n");
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_THAT(p.lines()[0],
              HasSubstr("unknown key 'material.corn.frictoin' (did you mean 'friction'?)"));
}

TEST(TomlReader, AllProblemsAreReportedTogether) {
  auto p = read_all(
      "[run]\nduration_s = 0\nthreads = 1000\nbogus = 1\n[[particle]]\nradius = -1\n"
      "[material.a]\n");
  EXPECT_EQ(p.size(), 5u) << all(p);
  EXPECT_THROW(p.throw_if_any(), io::InputError);
}

TEST(TomlReader, SyntaxErrorGivesFileLineColumn) {
  try {
    io::parse_toml_text("[run]\nduration_s = = 1\n", "broken.toml");
    FAIL() << "expected InputError";
  } catch (const io::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken.toml:2:"));
    EXPECT_THAT(e.what(), HasSubstr("TOML syntax error"));
  }
}

TEST(TomlReader, MissingFileIsAnInputError) {
  EXPECT_THROW(io::parse_toml_file("/nonexistent/scenario.toml"), io::InputError);
}

TEST(TomlReader, ClosestWordRejectsUnrelatedWords) {
  EXPECT_EQ(io::closest_word("radius", {"radius_m", "density"}), "radius_m");
  EXPECT_FALSE(io::closest_word("zzzzzz", {"radius", "density"}).has_value());
  EXPECT_EQ(io::edit_distance("kitten", "sitting"), 3u);
}

namespace {
std::string toml_error(const std::string& text) {
  try {
    io::parse_toml_text(text, "deep.toml");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "(no error)";
}
std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}
}  // namespace

// toml++ builds and frees its tree recursively: 60,000 levels overflowed the stack. The
// pre-scan refuses any nesting past kMaxTomlDepth, with the line, before toml++ sees the text.
TEST(TomlReader, NestingIsBoundedBeforeParsing) {
  const int limit = io::kMaxTomlDepth;
  const std::string nest = "nest more than 256 levels deep";
  EXPECT_THAT(toml_error("[" + repeat("a.", 59999) + "a]\n"), HasSubstr("deep.toml:1: tables"));
  EXPECT_THAT(toml_error("x = 1\n" + repeat("a.", 59999) + "a = 1\n"), HasSubstr("deep.toml:2:"));
  EXPECT_THAT(toml_error("a = " + repeat("[", 60000) + repeat("]", 60000)), HasSubstr(nest));
  EXPECT_THAT(toml_error("a = " + repeat("{b = ", 30000) + "1" + repeat("}", 30000)),
              HasSubstr(nest));
  // A header's tables and the statement's key add up.
  EXPECT_THAT(toml_error("[" + repeat("a.", 199) + "a]\n" + repeat("b.", 56) + "b = 1\n"),
              HasSubstr("deep.toml:2:"));
  // At the limit the text parses; one more level is refused.
  EXPECT_EQ(toml_error("[" + repeat("a.", limit - 1) + "a]\n"), "(no error)");
  EXPECT_THAT(toml_error("[" + repeat("a.", limit) + "a]\n"), HasSubstr(nest));
  EXPECT_EQ(toml_error(repeat("a.", limit - 1) + "a = 1\n"), "(no error)");
  EXPECT_THAT(toml_error(repeat("a.", limit) + "a = 1\n"), HasSubstr(nest));
  EXPECT_EQ(toml_error("a = " + repeat("[", limit - 1) + repeat("]", limit - 1)), "(no error)");
  EXPECT_THAT(toml_error("a = " + repeat("[", limit) + repeat("]", limit)), HasSubstr(nest));
  // Closed containers and separate statements do not add up.
  EXPECT_EQ(toml_error(repeat("a" + std::to_string(0) + "x = [[1], {b = 2}]\n", 1) +
                       repeat("[t]\nk = [[[1]]]\n", 1) + "v = [" + repeat("[1], ", 1000) + "]\n"),
            "(no error)");
  // Brackets and dots in strings and comments are text.
  EXPECT_EQ(toml_error("# " + repeat("[{.", 5000) + "\ns = \"" + repeat("[.{", 5000) +
                       "\"\nm = '''\n" + repeat("[[\"", 5000) +
                       "'''\nq = \"\\\"[[\"\n"
                       "\"a.b.c\" = 1\n"),
            "(no error)");
}

TEST(TomlReader, OversizeTextIsRefusedBeforeParsing) {
  EXPECT_THAT(toml_error(std::string(io::kMaxTomlBytes + 1, '#')),
              HasSubstr("more than the 16 MiB"));
}
