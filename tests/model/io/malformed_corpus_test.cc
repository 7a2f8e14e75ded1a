// Loads every file of tests/data/malformed/ with its loader and checks the InputError message:
// it must name the file and contain every substring that expect.txt gives for it (the key path or
// line, and the hint). See tests/data/malformed/README.md.
#include <dirent.h>
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "model/io/csv.h"
#include "model/io/errors.h"
#include "model/io/vehicle_io.h"
#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

const std::string kCorpusDir = std::string(YAWLAB_TEST_DIR) + "/data/malformed";

struct Case {
  std::string file;
  std::vector<std::string> expected;  // each must occur in the message
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

std::vector<Case> ReadExpectations() {
  std::vector<Case> cases;
  std::ifstream in(kCorpusDir + "/expect.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t tab = line.find('\t');
    if (tab == std::string::npos) continue;  // caught by ExpectationsAreWellFormed
    Case c{line.substr(0, tab), {}};
    size_t start = tab + 1;
    while (start <= line.size()) {
      const size_t next = line.find('\t', start);
      c.expected.push_back(line.substr(start, next - start));
      if (next == std::string::npos) break;
      start = next + 1;
    }
    cases.push_back(c);
  }
  return cases;
}

std::string LoadAndGetError(const std::string& file) {
  const std::string path = kCorpusDir + "/" + file;
  try {
    if (file.rfind("scenario_", 0) == 0) {
      LoadScenario(path);
    } else if (file.rfind("vehicle_", 0) == 0) {
      LoadVehicle(path);
    } else if (file.rfind("trace_", 0) == 0) {
      ReadCsv(path, "t_s");
    } else {
      ADD_FAILURE() << file << ": no loader for this name (scenario_, vehicle_ or trace_)";
      return "";
    }
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << file << " loaded without an InputError";
  return "";
}

class MalformedCorpusTest : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedCorpusTest, FailsWithAMessageNamingFileAndPlace) {
  const Case& c = GetParam();
  const std::string message = LoadAndGetError(c.file);
  EXPECT_NE(message.find(c.file), std::string::npos)
      << "the message does not name the file:\n  " << message;
  for (const std::string& expected : c.expected) {
    EXPECT_NE(message.find(expected), std::string::npos)
        << "message:  " << message << "\nexpected: " << expected;
  }
}

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  std::string name = info.param.file;
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedCorpusTest, ::testing::ValuesIn(ReadExpectations()),
                         CaseName);

TEST(MalformedCorpusIndexTest, EveryFileHasAnExpectationAndViceVersa) {
  std::set<std::string> files;
  DIR* dir = ::opendir(kCorpusDir.c_str());
  ASSERT_NE(dir, nullptr) << kCorpusDir;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (name != "." && name != ".." && name != "README.md" && name != "expect.txt") {
      files.insert(name);
    }
  }
  ::closedir(dir);
  std::set<std::string> listed;
  for (const Case& c : ReadExpectations()) {
    EXPECT_TRUE(listed.insert(c.file).second) << c.file << " is listed twice in expect.txt";
    for (const std::string& expected : c.expected) EXPECT_FALSE(expected.empty()) << c.file;
    EXPECT_EQ(files.count(c.file), 1u) << c.file << " is in expect.txt but not in the folder";
  }
  for (const std::string& file : files) {
    EXPECT_EQ(listed.count(file), 1u) << file << " has no line in expect.txt";
  }
  EXPECT_GE(listed.size(), 40u);
}

TEST(MalformedCorpusIndexTest, ExpectationsAreWellFormed) {
  std::ifstream in(kCorpusDir + "/expect.txt");
  ASSERT_TRUE(in) << kCorpusDir << "/expect.txt";
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    EXPECT_NE(line.find('\t'), std::string::npos) << "expect.txt:" << number << ": no tab";
  }
}

}  // namespace
}  // namespace yawlab
