// The shared TOML reader (io/toml_reader): what every input file's messages are made of.
#include "io/toml_reader.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"

using namespace micpdem;

namespace {

enum class Colour { kRed, kGreen, kBlue };

// The message of the InputError that `read` throws on a table parsed from `text`.
template <typename Read>
std::string error_of(const std::string& text, Read read) {
  const toml::table table = parse_toml_text(text, "f.toml");
  TableReader r(table, "f.toml", "[t]");
  try {
    read(r);
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message;
  }
  ADD_FAILURE() << "no error for: " << text;
  return "";
}

Colour colour(TableReader& r) {
  return r.choice("colour", Colour::kRed,
                  {{"red", Colour::kRed}, {"green", Colour::kGreen}, {"blue", Colour::kBlue}});
}

TEST(TomlReader, ChoiceMapsTheTextAndDefaultsWhenAbsent) {
  const toml::table table = parse_toml_text("colour = \"blue\"", "f.toml");
  TableReader r(table, "f.toml", "[t]");
  EXPECT_EQ(colour(r), Colour::kBlue);
  r.finish();  // the key counts as read
  const toml::table empty;
  TableReader e(empty, "f.toml", "[t]");
  EXPECT_EQ(colour(e), Colour::kRed);
}

TEST(TomlReader, ChoiceErrorsNameFileTableKeyValueAndTheChoices) {
  const std::string valid = "must be \"red\", \"green\" or \"blue\"";
  EXPECT_EQ(error_of("colour = \"teal\"", colour),
            "f.toml: [t] key 'colour' = \"teal\": " + valid);
  EXPECT_EQ(error_of("colour = 3", colour), "f.toml: [t] key 'colour' = 3: " + valid);
  EXPECT_EQ(error_of("colour = \"\"", colour), "f.toml: [t] key 'colour' = \"\": " + valid);
  // A caller's explanation replaces the generated list.
  EXPECT_EQ(error_of("colour = \"teal\"",
                     [](TableReader& r) {
                       return r.choice("colour", 0, {{"red", 0}, {"blue", 1}}, "must be a hue");
                     }),
            "f.toml: [t] key 'colour' = \"teal\": must be a hue");
}

TEST(TomlReader, RequiredChoiceHintsAtAMisspeltKey) {
  EXPECT_EQ(error_of("colur = \"red\"",
                     [](TableReader& r) {
                       return r.required_choice<Colour>(
                           "colour", {{"red", Colour::kRed}, {"blue", Colour::kBlue}});
                     }),
            "f.toml: [t] is missing key 'colour': must be \"red\" or \"blue\" (found unknown key "
            "'colur': misspelt?)");
}

TEST(TomlReader, UnknownKeysAreListedWithTheValidOnes) {
  EXPECT_EQ(error_of("a = 1\nzz = true",
                     [](TableReader& r) {
                       r.number("a", 0.0, positive, "must be > 0");
                       r.boolean("b", false);
                       r.finish();
                     }),
            "f.toml: [t] has unknown key 'zz' = true: valid keys are a, b");
}

TEST(TomlReader, NumbersMustBeFiniteAndPassTheCheck) {
  const auto read = [](TableReader& r) { return r.number("x", 1.0, positive, "must be > 0"); };
  EXPECT_EQ(error_of("x = -2", read), "f.toml: [t] key 'x' = -2: must be > 0");
  EXPECT_EQ(error_of("x = inf", read), "f.toml: [t] key 'x' = inf: must be > 0");
  EXPECT_EQ(error_of("x = \"2\"", read), "f.toml: [t] key 'x' = \"2\": must be > 0");
}

TEST(TomlReader, StringsTakeOneOrAnArray) {
  const toml::table table = parse_toml_text("one = \"a\"\nmany = [\"b\", \"c\"]", "f.toml");
  TableReader r(table, "f.toml", "[t]");
  EXPECT_EQ(r.strings("one", "names"), std::vector<std::string>({"a"}));
  EXPECT_EQ(r.strings("many", "names"), std::vector<std::string>({"b", "c"}));
  EXPECT_TRUE(r.strings("none", "names").empty());
  EXPECT_EQ(error_of("many = []", [](TableReader& t) { return t.strings("many", "names"); }),
            "f.toml: [t] key 'many' = []: names");
}

TEST(TomlReader, SyntaxErrorsNameFileLineAndColumn) {
  try {
    parse_toml_text("[t]\nx = = 1", "f.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("f.toml:2:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid TOML"), std::string::npos) << e.what();
  }
}

}  // namespace
