// The rules every swarm YAML file shares (config::Reader): one document, a mapping, valid UTF-8,
// bounded size, checked keys (unknown, duplicate, null) and strict numbers, each failing with
// "FILE:LINE:COL: FIELD = VALUE: problem".
#include "swarm/config/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "support/files.hpp"

namespace swarm::config {
namespace {

constexpr const char* kSource = "f.yaml";

ConfigError Catch(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", "", "", "");
}

ConfigError LoadError(const std::string& text) {
  return Catch([&] { Reader::LoadText(text, kSource); });
}

/// Checks `text`'s root against {a, b} and reads a and b as numbers.
ConfigError FieldsError(const std::string& text) {
  return Catch([&] {
    const Reader r(kSource);
    const Map m = r.Fields(Reader::LoadText(text, kSource), "", {"alpha", "b"});
    if (m.Has("alpha")) r.Number(m.Optional("alpha"), "alpha");
    r.Number(m.Required("b"), "b");
  });
}

TEST(ConfigReader, DuplicateKeysNameBothLines) {
  const ConfigError e = FieldsError("b: 0\nalpha: 1\nb: 5\n");
  EXPECT_EQ(e.field(), "b");
  EXPECT_EQ(e.value(), "5");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(std::string(e.what()), "f.yaml:3:1: b = 5: duplicate field (first given at line 1)");
}

TEST(ConfigReader, UnknownKeysNameTheKnownOnesAndTheClosest) {
  const ConfigError e = FieldsError("b: 0\nalpah: 1\n");
  EXPECT_EQ(e.field(), "alpah");
  EXPECT_EQ(std::string(e.what()),
            "f.yaml:2:1: alpah = 1: unknown field (known: alpha, b); did you mean 'alpha'?");
  EXPECT_EQ(std::string(FieldsError("b: 0\ncolour: red\n").what()),
            "f.yaml:2:1: colour = red: unknown field (known: alpha, b)");
}

TEST(ConfigReader, NullValuesAndMissingKeys) {
  EXPECT_EQ(std::string(FieldsError("b:\n").what()), "f.yaml:1:1: b = null: has no value");
  EXPECT_EQ(std::string(FieldsError("alpha: 1\n").what()), "f.yaml:1:1: b: is required");
}

TEST(ConfigReader, NumbersAreStrict) {
  for (const auto& [text, problem] : std::vector<std::pair<std::string, std::string>>{
           {"b: \"1.0\"\n", "must be a number, not a quoted string"},
           {"b: .inf\n", "must be a finite number"},
           {"b: -.nan\n", "must be a finite number"},
           {"b: 1e999\n", "is out of the range of a double"},
           {"b: 1.0.0\n", "must be a number"},
           {"b: !!str 1\n", "must be a number, not a value tagged tag:yaml.org,2002:str"},
           {"b: [1]\n", "must be a number"}}) {
    const ConfigError e = FieldsError(text);
    EXPECT_EQ(e.problem(), problem) << text;
    EXPECT_EQ(e.line(), 1) << text;
  }
}

TEST(ConfigReader, DocumentShape) {
  EXPECT_EQ(std::string(LoadError("").what()),
            "f.yaml: is empty (expected a YAML mapping of fields)");
  EXPECT_EQ(std::string(LoadError("# nothing\n").what()),
            "f.yaml: is empty (expected a YAML mapping of fields)");
  EXPECT_EQ(std::string(LoadError("a: 1\n---\na: 2\n").what()),
            "f.yaml: must hold exactly one YAML document, found 2");
  // yaml-cpp 0.7's LoadAll never ends on these (issue #1040): refused, not hung.
  for (const std::string endless : {",", ",\n,\n", "# x\n,"}) {
    EXPECT_NE(std::string(LoadError(endless).what()).find("found more than 2"), std::string::npos)
        << endless;
  }
  EXPECT_EQ(std::string(LoadError("- 1\n- 2\n").what()),
            "f.yaml:1:1: the file must be a YAML mapping of fields: `[1, 2]`");
  const ConfigError syntax = LoadError("a: [1\n");
  EXPECT_GT(syntax.line(), 0);
  EXPECT_NE(syntax.problem().find("YAML syntax error"), std::string::npos) << syntax.what();
}

TEST(ConfigReader, InvalidUtf8IsNamedAtItsLineAndColumn) {
  // An overlong '/', a lone continuation byte, a UTF-16 surrogate and a truncated sequence.
  for (const std::string bad : {"\xC0\xAF", "\x80", "\xED\xA0\x80", "\xE2\x82"}) {
    const ConfigError e = LoadError("a: 1\nname: ab" + bad + "\n");
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_EQ(e.column(), 9) << e.what();
    EXPECT_EQ(e.problem(), "is not valid UTF-8") << e.what();
  }
  EXPECT_NO_THROW(Reader::LoadText("name: \"Zürich → 東京 🤖\"\n", kSource));
}

TEST(ConfigReader, OversizedFilesAreRefusedBeforeParsing) {
  const std::filesystem::path dir = testing::TestDir("config_reader_test");
  const auto path = dir / "big.yaml";
  {
    std::ofstream out(path, std::ios::binary);
    out << "a: \"";
    out << std::string(kMaxFileBytes, 'x');
    out << "\"\n";
  }
  const ConfigError e = Catch([&] { Reader::LoadFile(path.string()); });
  EXPECT_EQ(e.file(), path.string());
  EXPECT_NE(e.problem().find("is larger than 16 MiB"), std::string::npos) << e.what();
  std::filesystem::remove(path);
}

TEST(ConfigReader, MissingFileAndDirectory) {
  EXPECT_NE(Catch([] { Reader::LoadFile("/nonexistent/f.yaml"); }).problem().find("cannot open"),
            std::string::npos);
  EXPECT_NE(Catch([] { Reader::LoadFile("/tmp"); }).problem().find("directory"), std::string::npos);
}

}  // namespace
}  // namespace swarm::config
