#include "model/io/json_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <type_traits>

#include "tests/test_support.h"

namespace yawlab {
namespace {

using test::Contains;
using test::ErrorOf;
using test::RuntimeErrorOf;

using nlohmann::json;

// Whether `text` contains `part` (gmock's HasSubstr without linking gmock).
// The message of the InputError `f` throws ("" and a test failure if it throws none).
class TempFile {
 public:
  explicit TempFile(const std::string& content, const std::string& suffix = ".json")
      : path_(::testing::TempDir() + "json_reader_test_" + std::to_string(::getpid()) + "_" +
              std::to_string(counter_++) + suffix) {
    std::ofstream(path_, std::ios::binary) << content;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

TEST(ParseJsonFileTest, ReadsAValidFile) {
  TempFile file(R"({"a": 1.5, "b": [1, 2]})");
  const json j = ParseJsonFile(file.path());
  EXPECT_EQ(j.at("a").get<double>(), 1.5);
  EXPECT_EQ(j.at("b").size(), 2u);
}

TEST(ParseJsonFileTest, MissingFileNamesTheFile) {
  const std::string message = ErrorOf([] { ParseJsonFile("/nonexistent/dir/x.json"); });
  EXPECT_TRUE(Contains(message, "/nonexistent/dir/x.json"));
  EXPECT_TRUE(Contains(message, "cannot open"));
  EXPECT_TRUE(Contains(message, "No such file"));
}

TEST(ParseJsonFileTest, DirectoryIsNotAFile) {
  const std::string dir = ::testing::TempDir();
  EXPECT_TRUE(Contains(ErrorOf([&] { ParseJsonFile(dir); }),
                       dir + ": cannot read file (it is a directory)"));
}

TEST(ParseJsonFileTest, EmptyFile) {
  TempFile file("  \n\n");
  const std::string message = ErrorOf([&] { ParseJsonFile(file.path()); });
  EXPECT_TRUE(Contains(message, file.path() + ": empty file"));
}

TEST(ParseJsonFileTest, TruncatedFileGivesLineAndColumn) {
  TempFile file("{\n  \"a\": 1,\n  \"b\": [1, 2");
  const std::string message = ErrorOf([&] { ParseJsonFile(file.path()); });
  EXPECT_TRUE(Contains(message, file.path() + ":3:"));
  EXPECT_TRUE(Contains(message, "unexpected end of input"));
  EXPECT_TRUE(Contains(message, "truncated"));
}

TEST(ParseJsonFileTest, NonJsonGivesLineAndColumn) {
  TempFile file("name = paper_sedan\n");
  const std::string message = ErrorOf([&] { ParseJsonFile(file.path()); });
  EXPECT_TRUE(Contains(message, file.path() + ":1:2: invalid JSON"));
}

TEST(ParseJsonTextTest, PositionOfAMissingComma) {
  // nlohmann reports the end of the offending token: the key "b" after the missing comma.
  const std::string message =
      ErrorOf([] { ParseJsonText("{\n  \"a\": 1\n  \"b\": 2\n}", "f.json"); });
  EXPECT_TRUE(Contains(message, "f.json:3:5: invalid JSON"));
}

TEST(ParseJsonTextTest, CommentsAreNotJson) {
  const std::string message = ErrorOf([] { ParseJsonText("{\"a\": 1 // one\n}", "f.json"); });
  EXPECT_TRUE(Contains(message, "f.json:1:"));
}

TEST(ParseJsonTextTest, NanLiteralIsAParseError) {
  const std::string message = ErrorOf([] { ParseJsonText("{\"a\": NaN}", "f.json"); });
  EXPECT_TRUE(Contains(message, "f.json:1:7: invalid JSON"));
}

TEST(ParseJsonTextTest, HintsForCommonHandEdits) {
  EXPECT_TRUE(Contains(ErrorOf([] { ParseJsonText("{\"a\": 1,\n}", "f.json"); }),
                       "f.json:2:1: invalid JSON"));
  EXPECT_TRUE(Contains(ErrorOf([] { ParseJsonText("{\"a\": 1,\n}", "f.json"); }),
                       "(a comma before the closing bracket?)"));
  EXPECT_TRUE(Contains(ErrorOf([] { ParseJsonText("{\"a\": [1, 2, ]}", "f.json"); }),
                       "(a comma before the closing bracket?)"));
  EXPECT_TRUE(Contains(ErrorOf([] { ParseJsonText("{\"a\": 1 // one\n}", "f.json"); }),
                       "(JSON has no comments)"));
  EXPECT_TRUE(Contains(ErrorOf([] { ParseJsonText("{'a': 1}", "f.json"); }),
                       "(JSON strings take double quotes)"));
  EXPECT_TRUE(Contains(ErrorOf([] { ParseJsonText("{\"a\": Infinity}", "f.json"); }),
                       "(JSON has no NaN or Infinity; give a finite number)"));
}

TEST(ParseJsonTextTest, HugeNumberIsNotFinite) {
  const std::string message = ErrorOf([] { ParseJsonText("{\n\"a\": 1e999}", "f.json"); });
  EXPECT_TRUE(Contains(message, "f.json:2:6"));
  EXPECT_TRUE(Contains(message, "1e999"));
  EXPECT_TRUE(Contains(message, "not a finite number"));
}

TEST(ParseJsonTextTest, DuplicateKeyNamesItsPath) {
  const std::string message =
      ErrorOf([] { ParseJsonText(R"({"a": {"zones": [{"x": 1}, {"x": 2, "x": 3}]}})", "f.json"); });
  EXPECT_TRUE(Contains(message, "f.json: duplicate key 'a.zones[1].x'"));
  // The same key in different objects is fine.
  EXPECT_NO_THROW(
      ParseJsonText(R"({"a": {"x": 1}, "b": {"x": 1}, "c": [{"x": 1}, {"x": 2}]})", "f.json"));
}

TEST(ParseJsonTextTest, ASkimmedKeyIsCheckedButNotStored) {
  const std::vector<std::string> skimmed = {"record"};
  const json doc = ParseJsonText(
      R"({"a": {"record": [1]}, "record": {"t": [{"x": 1}, {"y": [2, {"z": 3}]}]}, "n": 2})",
      "f.json", skimmed);
  EXPECT_EQ(doc["record"], json::object());         // read back empty, of its kind
  EXPECT_EQ(doc["a"]["record"], json::array({1}));  // only a top-level key is skimmed
  EXPECT_EQ(doc["n"], 2);
  EXPECT_EQ(ParseJsonText(R"({"record": [1, 2]})", "f.json", skimmed)["record"], json::array());
  EXPECT_EQ(ParseJsonText(R"({"record": 7})", "f.json", skimmed)["record"], 7);
  // What is not stored is still checked: a repeated key (its path counts skimmed array elements),
  // a repeated skimmed key itself, and the syntax.
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         ParseJsonText(R"({"record": {"t": [{"x": 1}, {"x": 2, "x": 3}]}})",
                                       "f.json", skimmed);
                       }),
                       "f.json: duplicate key 'record.t[1].x'"));
  EXPECT_TRUE(Contains(
      ErrorOf([&] { ParseJsonText(R"({"record": {}, "record": {}})", "f.json", skimmed); }),
      "duplicate key 'record'"));
  EXPECT_TRUE(
      Contains(ErrorOf([&] { ParseJsonText("{\"record\": {\"t\": [1,]}}", "f.json", skimmed); }),
               "f.json:1:"));
  EXPECT_NO_THROW(ParseJsonText(R"({"record": {"x": 1, "y": {"x": 1}}})", "f.json", skimmed));
}

TEST(NearestNameTest, TyposTranspositionsAndUnitSuffixes) {
  const std::vector<std::string> keys = {"friction_coefficient", "right_side_factor", "type",
                                         "mass_kg", "duration_s"};
  EXPECT_EQ(NearestName("frictoin_coefficient", keys), "friction_coefficient");
  EXPECT_EQ(NearestName("friction_coeficient", keys), "friction_coefficient");
  EXPECT_EQ(NearestName("Type", keys), "type");
  EXPECT_EQ(NearestName("mass", keys), "mass_kg");
  EXPECT_EQ(NearestName("duration", keys), "duration_s");
  EXPECT_EQ(NearestName("speed", keys), "");
  EXPECT_EQ(NearestName("x", {}), "");
}

TEST(FormatNumberForMessageTest, ShortestForm) {
  EXPECT_EQ(FormatNumberForMessage(720), "720");
  EXPECT_EQ(FormatNumberForMessage(-720), "-720");
  EXPECT_EQ(FormatNumberForMessage(0.01), "0.01");
  EXPECT_EQ(FormatNumberForMessage(1e-5), "1e-05");
  EXPECT_EQ(FormatNumberForMessage(22.2222222222), "22.2222222222");
}

// A reader keeps a pointer to its object, so it cannot be built from a temporary.
static_assert(!std::is_constructible_v<JsonObjectReader, json&&, std::string>);
static_assert(std::is_constructible_v<JsonObjectReader, const json&, std::string>);

TEST(JsonObjectReaderTest, ReadsEveryKind) {
  const json j = json::parse(R"({
    "x": 2.5, "n": 3, "s": "ramp", "b": true, "o": {"y": -1},
    "arr": [{"k": 1}, {"k": 2}], "nums": [1, 2.5]
  })");
  JsonObjectReader r(j, "f.json");
  EXPECT_EQ(r.Number("x", 0, 10), 2.5);
  EXPECT_EQ(r.Number("n", 0, 10), 3.0);  // an integer is a number
  EXPECT_EQ(r.NumberOr("missing", 7.0, 0, 1), 7.0);
  EXPECT_EQ(r.String("s", {"ramp", "step"}), "ramp");
  EXPECT_TRUE(r.Bool("b"));
  EXPECT_FALSE(r.BoolOr("missing_bool", false));
  EXPECT_EQ(r.StringOr("missing_string", "d"), "d");
  EXPECT_EQ(r.IntegerOr("missing_int", 4, 0, 9), 4);
  JsonObjectReader o = r.Object("o");
  EXPECT_EQ(o.KeyPath("y"), "o.y");
  EXPECT_EQ(o.Number("y", -5, 5), -1.0);
  o.Finish();
  std::vector<JsonObjectReader> arr = r.ObjectArray("arr", 1);
  ASSERT_EQ(arr.size(), 2u);
  EXPECT_EQ(arr[1].key_prefix(), "arr[1]");
  for (JsonObjectReader& element : arr) {
    element.Number("k", 0, 5);
    element.Finish();
  }
  EXPECT_EQ(r.NumberArray("nums", 0, 3), (std::vector<double>{1, 2.5}));
  EXPECT_FALSE(r.Has("absent"));
  EXPECT_NO_THROW(r.Finish());
}

TEST(JsonObjectReaderTest, IntegerRejectsFractions) {
  const json j = json::parse(R"({"n": 3, "f": 3.0, "g": 2.5})");
  JsonObjectReader r(j, "f.json");
  EXPECT_EQ(r.Integer("n", 0, 9), 3);
  EXPECT_EQ(r.Integer("f", 0, 9), 3);
  EXPECT_TRUE(Contains(ErrorOf([&] { r.Integer("g", 0, 9); }),
                       "f.json: key 'g': expected an integer in [0, 9], got 2.5"));
}

TEST(JsonObjectReaderTest, NotAnObject) {
  const json j = json::parse("[1, 2]");
  EXPECT_TRUE(Contains(ErrorOf([&] { JsonObjectReader(j, "f.json"); }),
                       "f.json: expected a JSON object at the top level, got an array [1,2]"));
  const json k = json::parse(R"({"friction": 0.4})");
  JsonObjectReader r(k, "f.json");
  EXPECT_TRUE(Contains(ErrorOf([&] { r.Object("friction"); }),
                       "f.json: key 'friction': expected an object, got 0.4"));
}

TEST(JsonObjectReaderTest, WrongTypeMessageGivesRangeAndUnit) {
  const json j = json::parse(R"({"steering": {"amplitude_sw_deg": "abc"}})");
  JsonObjectReader r(j, "data/scenarios/x.json");
  JsonObjectReader steering = r.Object("steering");
  EXPECT_EQ(ErrorOf([&] { steering.Number("amplitude_sw_deg", -720, 720, "deg"); }),
            "data/scenarios/x.json: key 'steering.amplitude_sw_deg': expected a number in "
            "[-720, 720] deg, got \"abc\"");
}

TEST(JsonObjectReaderTest, BoolNullAndStringAreNotNumbers) {
  const json j = json::parse(R"({"b": true, "z": null, "s": "1.5"})");
  JsonObjectReader r(j, "f.json");
  EXPECT_TRUE(Contains(ErrorOf([&] { r.Number("b", 0, 1); }), "key 'b': expected a number"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.Number("z", 0, 1); }), "got null"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.NumberOr("s", 0.5, 0, 2); }), "got \"1.5\""));
}

TEST(JsonObjectReaderTest, NonFiniteNumbersAreRejected) {
  json j;
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  j["inf"] = std::numeric_limits<double>::infinity();
  JsonObjectReader r(j, "f.json");
  EXPECT_TRUE(Contains(ErrorOf([&] { r.Number("nan", -1e300, 1e300); }),
                       "f.json: key 'nan': expected a number in [-1e+300, 1e+300], got NaN"));
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         r.Number("inf", -std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::infinity());
                       }),
                       "f.json: key 'inf': expected a finite number, got inf"));
}

TEST(JsonObjectReaderTest, OutOfRange) {
  const json j = json::parse(R"({"duration_s": 601})");
  JsonObjectReader r(j, "f.json");
  EXPECT_EQ(ErrorOf([&] { r.Number("duration_s", 0.01, 600, "s"); }),
            "f.json: key 'duration_s': expected a number in [0.01, 600] s, got 601");
}

TEST(JsonObjectReaderTest, MissingRequiredKeyGivesWhatIsExpected) {
  const json j = json::parse(R"({"name": "x"})");
  JsonObjectReader r(j, "f.json");
  EXPECT_EQ(ErrorOf([&] { r.Number("duration_s", 0.01, 600, "s"); }),
            "f.json: missing required key 'duration_s' (a number in [0.01, 600], s)");
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         r.String("type", {"ramp", "step"});
                       }),
                       "missing required key 'type' (one of \"ramp\", \"step\")"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.Object("friction"); }),
                       "missing required key 'friction' (an object)"));
}

TEST(JsonObjectReaderTest, MissingRequiredKeyWithATypoSaysSo) {
  const json j = json::parse(R"({"friction": {"frictoin_coefficient": 0.4}})");
  JsonObjectReader r(j, "data/scenarios/x.json");
  JsonObjectReader friction = r.Object("friction");
  const std::string message = ErrorOf([&] { friction.Number("friction_coefficient", 0.05, 1.5); });
  EXPECT_TRUE(Contains(message,
                       "data/scenarios/x.json: unknown key "
                       "'friction.frictoin_coefficient' (did you mean "
                       "'friction_coefficient'?)"));
  EXPECT_TRUE(Contains(message, "'friction.friction_coefficient' is required"));
}

TEST(JsonObjectReaderTest, FinishRejectsUnknownKeysWithASuggestion) {
  const json j = json::parse(R"({"friction": {"type": "uniform", "friction_coefficient": 0.4,
                                              "right_sied_factor": 0.5}})");
  JsonObjectReader r(j, "data/scenarios/x.json");
  JsonObjectReader friction = r.Object("friction");
  friction.String("type");
  friction.Number("friction_coefficient", 0.05, 1.5);
  EXPECT_EQ(friction.NumberOr("right_side_factor", 1.0, 0.05, 20), 1.0);
  EXPECT_EQ(ErrorOf([&] { friction.Finish(); }),
            "data/scenarios/x.json: unknown key 'friction.right_sied_factor' (did you mean "
            "'right_side_factor'?)");
}

TEST(JsonObjectReaderTest, FinishListsValidKeysWhenNothingIsClose) {
  const json j = json::parse(R"({"a": 1, "zzzzzz": 2, "yyyyyy": 3})");
  JsonObjectReader r(j, "f.json");
  r.Number("a", 0, 2);
  r.NumberOr("b", 0, 0, 2);
  const std::string message = ErrorOf([&] { r.Finish(); });
  EXPECT_TRUE(Contains(message, "f.json: unknown key 'yyyyyy' (valid keys here: a, b)"));
  EXPECT_TRUE(Contains(message, "also unknown: 'zzzzzz'"));
}

TEST(JsonObjectReaderTest, StringNotAllowedSuggests) {
  const json j = json::parse(R"({"steering": {"type": "rmap"}})");
  JsonObjectReader r(j, "f.json");
  JsonObjectReader steering = r.Object("steering");
  EXPECT_EQ(ErrorOf([&] {
              steering.String("type", {"ramp", "step", "sine"});
            }),
            "f.json: key 'steering.type': expected one of \"ramp\", \"step\", \"sine\", got "
            "\"rmap\" (did you mean \"ramp\"?)");
}

TEST(JsonObjectReaderTest, ArraysCheckEveryElementWithItsIndex) {
  const json j = json::parse(R"({"zones": [{"mu": 1}, 3], "nums": [1, "x"], "few": []})");
  JsonObjectReader r(j, "f.json");
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ObjectArray("zones"); }),
                       "f.json: key 'zones[1]': expected an object, got 3"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.NumberArray("nums", 0, 5); }),
                       "f.json: key 'nums[1]': expected a number in [0, 5], got \"x\""));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ObjectArray("few", 1); }),
                       "key 'few': expected an array of at least 1 object, got 0"));
}

TEST(JsonObjectReaderTest, HasMakesAKeyValidWithoutConsumingIt) {
  const json j = json::parse(R"({"plant_factors": {}})");
  JsonObjectReader r(j, "f.json");
  EXPECT_TRUE(r.Has("plant_factors"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.Finish(); }), "unknown key 'plant_factors'"));
}

TEST(JsonObjectReaderTest, FailNamesTheKeyPath) {
  const json j = json::parse(R"({"steering": {"end_s": 0.5}})");
  JsonObjectReader r(j, "f.json");
  JsonObjectReader steering = r.Object("steering");
  EXPECT_EQ(ErrorOf([&] { steering.Fail("end_s", "must be after start_s"); }),
            "f.json: key 'steering.end_s': must be after start_s");
}

}  // namespace
}  // namespace yawlab
