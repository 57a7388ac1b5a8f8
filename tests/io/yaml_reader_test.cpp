// io::YamlReader, the reading shared by the YAML loaders: every mistake is reported as the
// loader's own error, naming the file, the line of the node and the key path.
#include "fdi/io/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "fdi/io/yaml_scalars.hpp"

namespace fdi::io {
namespace {

// A loader's own error, as ScenarioError and SiteError are.
struct LoaderError : InvalidArgument {
  LoaderError(const std::string& file, int line, const std::string& key, const std::string& p)
      : InvalidArgument(FormatFileError(file, line, key, p)), line(line), key(key) {}
  int line;
  std::string key;
};

YamlReader Reader() { return YamlReader("f.yaml", YamlReader::Throwing<LoaderError>()); }

// What `read` throws, as the loader's error (a test failure if it throws nothing).
template <class Read>
std::string ErrorOf(Read&& read) {
  try {
    read();
  } catch (const LoaderError& e) {
    return e.what();
  }
  ADD_FAILURE() << "nothing thrown";
  return "";
}

TEST(YamlReader, MistakesNameTheFileTheNodesLineAndTheKey) {
  YamlReader r = Reader();
  const YAML::Node root = r.Parse("a: 1\nb:\n  c: x\n");
  EXPECT_EQ(ErrorOf([&] { r.Fail(root["b"]["c"], "b.c", "wrong"); }), "f.yaml:3: b.c: wrong");
  // A node the file lacks has no line; a problem of the whole file no key.
  EXPECT_EQ(ErrorOf([&] { r.Fail(root["z"], "z", "missing"); }), "f.yaml: z: missing");
  EXPECT_EQ(ErrorOf([&] { r.FailAt(0, "", "empty"); }), "f.yaml: empty");
  try {
    r.FailAt(7, "k", "p");
  } catch (const LoaderError& e) {
    EXPECT_EQ(e.line, 7);
    EXPECT_EQ(e.key, "k");
  }
  // A value's line is where the value starts: b's map starts at c.
  EXPECT_EQ(YamlReader::LineOf(root["a"]), 1);
  EXPECT_EQ(YamlReader::LineOf(root["b"]), 3);
  EXPECT_EQ(YamlReader::LineOf(root["nothing"]), 0);
}

TEST(YamlReader, WithoutAThrowerOfItsOwnTheErrorIsAFileError) {
  const YamlReader plain("g.yaml");
  try {
    plain.FailAt(2, "k", "p");
    FAIL() << "nothing thrown";
  } catch (const FileError& e) {
    EXPECT_STREQ(e.what(), "g.yaml:2: k: p");
    EXPECT_EQ(e.file(), "g.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "k");
  }
  // A Thrower that returns: the mistake is still not let through.
  const YamlReader lax("h.yaml",
                       [](const std::string&, int, const std::string&, const std::string&) {});
  EXPECT_THROW(lax.FailAt(1, "k", "p"), FileError);
}

TEST(YamlReader, TextThatIsNotYamlIsMalformedAtItsLine) {
  const YamlReader r = Reader();
  const std::string e = ErrorOf([&] { r.Parse("a: 1\nb: [1, 2\n"); });
  EXPECT_EQ(e.rfind("f.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find(": malformed YAML: "), std::string::npos) << e;
}

TEST(YamlReader, AFileIsReadOrSaidUnreadableOrNotYaml) {
  const std::string path = ::testing::TempDir() + "yaml_reader_test.yaml";
  std::ofstream(path) << "x: 3\n";
  EXPECT_EQ(YamlReader(path).LoadFile()["x"].as<int>(), 3);
  std::ofstream(path) << "x: 3\ny: {\n";
  try {
    YamlReader(path).LoadFile();
    FAIL() << "bad YAML loaded";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
    EXPECT_GT(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find(": not YAML ("), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  EXPECT_EQ(ErrorOf([&] { YamlReader(path, YamlReader::Throwing<LoaderError>()).LoadFile(); }),
            path + ": cannot be read");
  // The loaders that take one message (a fleet file) get the same.
  try {
    LoadYamlFile<InvalidArgument>(path);
    FAIL() << "a missing file loaded";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.what(), path + ": cannot be read");
  }
}

TEST(YamlReader, ScalarsAreCheckedForTheirType) {
  const YamlReader r = Reader();
  const YAML::Node n =
      r.Parse("num: 2.5\nword: x\ninf: .inf\nint: 7\nfrac: 7.5\nlist: [1]\nempty: ''\n");
  EXPECT_DOUBLE_EQ(r.Number(n["num"], "num"), 2.5);
  EXPECT_EQ(ErrorOf([&] { r.Number(n["word"], "word"); }),
            "f.yaml:2: word: expected a number, got 'x'");
  EXPECT_EQ(ErrorOf([&] { r.Number(n["inf"], "inf"); }),
            "f.yaml:3: inf: must be finite, got '.inf'");
  EXPECT_EQ(ErrorOf([&] { r.Number(n["list"], "list"); }), "f.yaml:6: list: expected a number");
  EXPECT_EQ(r.Integer(n["int"], "int"), 7);
  EXPECT_EQ(ErrorOf([&] { r.Integer(n["frac"], "frac"); }),
            "f.yaml:5: frac: expected an integer, got '7.5'");
  EXPECT_EQ(r.Integer(n["int"], "int", 7, 8), 7);
  EXPECT_EQ(ErrorOf([&] { r.Integer(n["int"], "int", 8, 9); }),
            "f.yaml:4: int: must be in 8..9, got 7");
  EXPECT_EQ(r.String(n["empty"], "empty"), "");
  EXPECT_EQ(ErrorOf([&] { r.String(n["list"], "list"); }), "f.yaml:6: list: expected a string");
  EXPECT_EQ(ErrorOf([&] { r.NonEmptyString(n["empty"], "empty"); }),
            "f.yaml:7: empty: expected a non-empty string");
  EXPECT_EQ(r.NonEmptyString(n["word"], "word"), "x");
}

TEST(YamlReader, AMapHasOnlyItsKeysEachOnceAndTheRequiredOnes) {
  YamlReader r = Reader();
  const auto check = [&](const std::string& text) {
    return ErrorOf([&] { r.CheckMap(r.Parse(text), "top", {"a", "b"}, {"a"}); });
  };
  EXPECT_EQ(check("a: 1\ncolour: red\n"),
            "f.yaml:2: top.colour: unknown key (expected one of: a, b)");
  EXPECT_EQ(check("a: 1\nb: 2\nb: 3\n"), "f.yaml:3: top.b: duplicated key");
  EXPECT_EQ(check("b: 2\n"), "f.yaml:1: top.a: required key is missing");
  EXPECT_EQ(check("[x]: 1\n"), "f.yaml:1: top: a key must be a plain name");
  EXPECT_EQ(check("[1, 2]\n"), "f.yaml:1: top: expected a map of keys");
  const YAML::Node m = r.Parse("x: 1\n");
  EXPECT_EQ(ErrorOf([&] { r.Required(m, "s", "y"); }), "f.yaml:1: s.y: required key is missing");
  EXPECT_EQ(r.Required(m, "s", "x").as<int>(), 1);
}

TEST(YamlReader, TheLineOfAKeyIsThatOfItsLongestRecordedPrefix) {
  YamlReader r = Reader();
  const YAML::Node root = r.Parse("name: t\nplatoon:\n  vehicles: 3\n  gains: [1, 2]\n");
  r.CheckMap(root, "", {"name", "platoon"});
  r.CheckMap(root["platoon"], "platoon", {"vehicles", "gains"});
  EXPECT_EQ(r.KeyLine("platoon.gains[1]"), 4);
  EXPECT_EQ(r.KeyLine("platoon.vehicles"), 3);
  EXPECT_EQ(r.KeyLine("platoon.colour"), 2);
  EXPECT_EQ(r.KeyLine("noise.ir_m"), 0);
  EXPECT_EQ(YamlReader::Join("", "a"), "a");
  EXPECT_EQ(YamlReader::Join("a", "b"), "a.b");
  EXPECT_EQ(YamlReader::Index("faults", 2), "faults[2]");
  EXPECT_EQ(YamlReader::JoinNames({"a", "b", "c"}), "a, b, c");
}

}  // namespace
}  // namespace fdi::io
