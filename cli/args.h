// The command line of a yawlab verb: its options, declared once (VerbSpec), parsed strictly and
// turned into the verb's --help (by CLI11). The scheme every verb follows is in docs/cli.md.
#pragma once

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace yawlab::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One option, without the "--". `value` names what it takes (FILE, N, "lq_preview|preview"); an
// empty `value` makes it a flag. `help` is one line or more of its --help text.
struct OptionSpec {
  std::string name;
  std::string value;
  std::string help;
};

// A verb's command line. `usage` is the synopsis after "yawlab VERB" (a line each form);
// `description` comes before the options in --help and `footer` after them; `renamed` maps the
// spellings the verb no longer takes to the option that replaced each.
struct VerbSpec {
  std::string verb;
  std::vector<std::string> usage;
  std::string description;
  std::vector<OptionSpec> options;
  std::string footer;
  std::vector<std::pair<std::string, std::string>> renamed;

  std::set<std::string> Valued() const;  // the options that take a value
  std::set<std::string> Flags() const;   // the flags
  std::string Help() const;              // the --help text
};

class Args {
 public:
  // Parses `argv` (after the verb): `--name value`, `--name=value` and `--flag`; the value is the
  // next argument whatever it looks like (--map -YawRate=yaw_rate_radps), and the last of a
  // repeated option counts. Throws UsageError for an unknown option (naming the nearest valid one
  // and every valid one), a spelling the verb no longer takes (naming its replacement), a flag
  // given a value, a missing value or a stray argument.
  Args(const std::vector<std::string>& argv, const VerbSpec& spec);
  bool Has(const std::string& name) const;
  std::string Get(const std::string& name, const std::string& fallback) const;
  bool Flag(const std::string& name) const { return flags_.count(name) > 0; }
  // --name as a whole number in [lo, hi], `fallback` when absent; UsageError otherwise.
  long long Integer(const std::string& name, long long fallback, long long lo, long long hi) const;
  // --name as a finite number in [lo, hi], `fallback` when absent; UsageError otherwise.
  double Number(const std::string& name, double fallback, double lo, double hi) const;
  // --plots / --no-plots (at most one of them): whether to draw, `fallback` when neither is given.
  bool Plots(bool fallback) const;
  bool help() const { return help_; }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  bool help_ = false;
};

// Splits "a,b,c" into its non-empty parts.
std::vector<std::string> SplitList(const std::string& s);

// `text` as a finite number, for the option `option` (without "--"); UsageError otherwise.
double ParseNumber(const std::string& option, const std::string& text);

// The options every verb that draws takes: --plots and --no-plots, the one that is the verb's
// default saying so.
std::vector<OptionSpec> PlotOptions(bool default_on);
// `a` followed by `b`.
std::vector<OptionSpec> Joined(std::vector<OptionSpec> a, const std::vector<OptionSpec>& b);

}  // namespace yawlab::cli
