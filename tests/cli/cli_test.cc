// The yawlab command as a user meets it: the README's examples reproduce their printed output,
// malformed inputs exit 2 with the message and leave no output behind, usage errors exit 2.
#include <elf.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/run_yawlab.h"

namespace {

const std::string kSourceDir = std::string(YAWLAB_TEST_DIR) + "/..";

using yawlab::test::RunYawlab;
using yawlab::test::Slurp;
using yawlab::test::YawlabRun;

bool Exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string Scratch(const std::string& name) {
  return yawlab::test::ScratchWithData("cli_" + name);
}

// The README's example blocks: an indented "$ build/cli/yawlab VERB ..." line (with "\"
// continuations) followed by the lines it printed, up to the next blank line.
struct Example {
  std::string args;
  std::vector<std::string> output;
};
std::vector<Example> ReadmeExamples(const std::string& verb) {
  std::istringstream in(Slurp(kSourceDir + "/README.md"));
  std::vector<Example> examples;
  std::string line;
  const std::string prefix = "    $ build/cli/yawlab " + verb;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    Example e;
    std::string command = line.substr(std::string("    $ build/cli/yawlab ").size());
    while (!command.empty() && command.back() == '\\') {
      command.pop_back();
      std::getline(in, line);
      command += line.substr(line.find_first_not_of(' '));
    }
    e.args = command;
    while (std::getline(in, line) && line.rfind("    ", 0) == 0) e.output.push_back(line.substr(4));
    examples.push_back(e);
  }
  return examples;
}

void ExpectReadmeOutput(const std::string& verb) {
  const std::vector<Example> examples = ReadmeExamples(verb);
  ASSERT_FALSE(examples.empty()) << "no README example of yawlab " << verb;
  for (const Example& e : examples) {
    const YawlabRun r = RunYawlab(e.args, Scratch(verb));
    EXPECT_EQ(r.exit_code, 0) << e.args << "\n" << r.err;
    std::vector<std::string> lines;
    std::istringstream out(r.out);
    for (std::string l; std::getline(out, l);) lines.push_back(l);
    EXPECT_EQ(lines, e.output) << "README example 'yawlab " << e.args << "' no longer prints "
                               << "what the README says";
  }
}

TEST(Cli, ReadmeSimulateExampleReproducesItsOutput) { ExpectReadmeOutput("simulate"); }
TEST(Cli, ReadmeCompareExampleReproducesItsOutput) { ExpectReadmeOutput("compare"); }

// Every malformed scenario and vehicle file of the corpus, through the command: exit 2, the
// message on stderr, and no output folder.
TEST(Cli, MalformedInputsExitTwoWithTheMessageAndWriteNothing) {
  std::istringstream expect(Slurp(kSourceDir + "/tests/data/malformed/expect.txt"));
  const std::string dir = Scratch("malformed");
  int checked = 0;
  for (std::string line; std::getline(expect, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string file, substring;
    std::getline(fields, file, '\t');
    std::getline(fields, substring, '\t');
    const std::string path = kSourceDir + "/tests/data/malformed/" + file;
    std::string args;
    if (file.rfind("scenario_", 0) == 0) {
      args = "simulate --scenario '" + path + "' --out out";
    } else if (file.rfind("vehicle_", 0) == 0) {
      args = "simulate --vehicle '" + path + "' --out out";
    } else {
      continue;  // traces: read by `yawlab fit` (tests/tuning/fit_test.cc)
    }
    const YawlabRun r = RunYawlab(args, dir);
    EXPECT_EQ(r.exit_code, 2) << file;
    EXPECT_NE(r.err.find(file), std::string::npos) << file << ": " << r.err;
    EXPECT_NE(r.err.find(substring), std::string::npos) << file << ": " << r.err;
    EXPECT_FALSE(Exists(dir + "/out")) << file << " left an output folder";
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

TEST(Cli, UsageErrorsExitTwoAndHelpExitsZero) {
  const std::string dir = Scratch("usage");
  EXPECT_EQ(RunYawlab("frobnicate", dir).exit_code, 2);
  const YawlabRun bad = RunYawlab("simulate --scenaro x.json", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown option '--scenaro'"), std::string::npos) << bad.err;
  EXPECT_EQ(RunYawlab("simulate --help", dir).exit_code, 0);
  EXPECT_EQ(RunYawlab("compare --help", dir).exit_code, 0);
  EXPECT_EQ(RunYawlab("tune --help", dir).exit_code, 0);
  EXPECT_EQ(RunYawlab("--version", dir).exit_code, 0);
  EXPECT_EQ(RunYawlab("simulate --controller data/controllers/nope.json", dir).exit_code, 2);
  const YawlabRun driver = RunYawlab("suite --driver robot --no-plots", dir);
  EXPECT_EQ(driver.exit_code, 2);
  EXPECT_NE(driver.err.find("--driver needs preview or lq_preview, got 'robot'"), std::string::npos)
      << driver.err;
}

// docs/cli.md: one option scheme. A misspelt option names the nearest, an old spelling names its
// replacement, and the malformed ones say what is wrong; none of them runs anything.
TEST(Cli, OptionsFollowOneSchemeAndMistakesNameTheFix) {
  const std::string dir = Scratch("scheme");
  const auto fails_with = [&](const std::string& args, const std::string& message) {
    const YawlabRun r = RunYawlab(args + " --out " + dir + "/out", dir);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(Exists(dir + "/out")) << args << " wrote an output";
  };
  fails_with("simulate --scenaro x.json", "; did you mean --scenario?");
  fails_with("simulate --controler none", "; did you mean --controller?");
  fails_with("compare --controller none", "; did you mean --controllers?");
  fails_with("simulate --plot", "option --plot is now --plots");
  fails_with("compare --scenario data/scenarios/jturn_slippery.json",
             "option --scenario is now --scenarios");
  fails_with("verify --controller data/controllers/msmc_default.json --json r.json",
             "option --json is now --out");
  fails_with("simulate --plots --no-plots", "give --plots or --no-plots, not both");
  fails_with("simulate --plots=yes", "option --plots is a flag and takes no value");
  fails_with("simulate stray", "unexpected argument 'stray'");
  const YawlabRun no_value = RunYawlab("simulate --out", dir);
  EXPECT_EQ(no_value.exit_code, 2);
  EXPECT_NE(no_value.err.find("option --out needs a value"), std::string::npos) << no_value.err;
  // Nothing near: the valid options, and no guess.
  const YawlabRun far = RunYawlab("simulate --frobnicate 1", dir);
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("(valid: --scenario --controller"), std::string::npos) << far.err;
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
  // A value is the next argument whatever it looks like: a sign-flipping map starts with '-'.
  EXPECT_EQ(RunYawlab("fit --map -YawRate=yaw_rate_radps --help", dir).exit_code, 0);
  // Every verb's --help is made from its options: the synopsis, each option, --help itself.
  for (const char* verb : {"simulate", "compare", "fit", "tune", "verify", "suite", "montecarlo"}) {
    const YawlabRun help = RunYawlab(std::string(verb) + " --help", dir);
    EXPECT_EQ(help.exit_code, 0) << verb;
    EXPECT_EQ(help.out.rfind(std::string("usage: yawlab ") + verb + " ", 0), 0u) << help.out;
    EXPECT_NE(help.out.find("\n  -h,--help "), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("Exit code: 0"), std::string::npos) << help.out;
    for (const std::string& line : {std::string("\n  --out "), std::string("\n  --plots ")}) {
      if (std::string(verb) == "simulate" || std::string(verb) == "compare") {
        EXPECT_NE(help.out.find(line), std::string::npos) << verb << " lacks" << line;
      }
    }
  }
}

// Whether the ELF file at `path` names a program interpreter (the dynamic loader): false for a
// statically linked program, which loads no shared library.
bool IsDynamicallyLinked(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  Elf64_Ehdr header{};
  in.read(reinterpret_cast<char*>(&header), sizeof header);
  EXPECT_TRUE(in && std::memcmp(header.e_ident, ELFMAG, SELFMAG) == 0) << path << ": not ELF";
  for (int i = 0; i < header.e_phnum; ++i) {
    Elf64_Phdr segment{};
    in.seekg(static_cast<std::streamoff>(header.e_phoff + i * header.e_phentsize));
    in.read(reinterpret_cast<char*>(&segment), sizeof segment);
    if (in && segment.p_type == PT_INTERP) return true;
  }
  return false;
}

// The command loads MPI, Ceres and NLopt only in the verbs program, for the verbs that need them
// (cli/main.cc): it is linked statically (then it loads no library at all), or, in a sanitized
// build, the libraries the loader gives it are none of theirs; and a verb of the program still
// runs.
TEST(Cli, TheCommandItselfLoadsNoMpiCeresOrNloptLibrary) {
  const std::string dir = Scratch("libraries");
  if (IsDynamicallyLinked(YAWLAB_BINARY)) {
    const YawlabRun loaded = RunYawlab("", dir, "LD_TRACE_LOADED_OBJECTS=1");
    ASSERT_EQ(loaded.exit_code, 0) << loaded.err;
    EXPECT_NE(loaded.out.find("libc.so"), std::string::npos) << loaded.out;
    for (const char* library : {"libmpi", "libceres", "libnlopt", "libglog", "libcholmod"}) {
      EXPECT_EQ(loaded.out.find(library), std::string::npos) << library << " in\n" << loaded.out;
    }
  }
  const YawlabRun verb = RunYawlab("verify --help", dir);
  EXPECT_EQ(verb.exit_code, 0) << verb.err;
  EXPECT_EQ(verb.out.rfind("usage: yawlab verify ", 0), 0u) << verb.out;
}

TEST(Cli, AnUnwritableOutputFolderIsAClearErrorAndLeavesNoFile) {
  const std::string dir = Scratch("unwritable");
  std::ofstream(dir + "/blocker") << "a file where the output folder should go\n";
  const YawlabRun r = RunYawlab("simulate --out blocker/run", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("blocker/run"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(dir + "/blocker/run"));
}

// The data folder: a build-tree command uses the source tree's data/, and YAWLAB_DATA_DIR in the
// environment overrides it (an installed command's lookup beside its binary is checked by
// tests/install/consumer_test.cmake). Each case is a process of its own, so setenv is local to it.
TEST(Cli, ABuildTreeCommandUsesTheSourceDataAndYawlabDataDirOverridesIt) {
  const std::string dir = Scratch("data_dir");
  ::unsetenv("YAWLAB_DATA_DIR");
  const YawlabRun built = RunYawlab("simulate --out built", dir);
  ASSERT_EQ(built.exit_code, 0) << built.err;
  EXPECT_NE(built.out.find("(" YAWLAB_DATA_DIR "/scenarios/jturn_slippery.json)"),
            std::string::npos)
      << built.out;
  ::setenv("YAWLAB_DATA_DIR", (dir + "/data").c_str(), 1);
  const YawlabRun overridden = RunYawlab("simulate --out overridden", dir);
  ::unsetenv("YAWLAB_DATA_DIR");
  ASSERT_EQ(overridden.exit_code, 0) << overridden.err;
  EXPECT_NE(overridden.out.find("(" + dir + "/data/scenarios/jturn_slippery.json)"),
            std::string::npos)
      << overridden.out;
}

}  // namespace
