// A small strict argument parser for the yawlab verbs: `--name value` and `--flag`, unknown options
// rejected with the list of valid ones (exit code 2).
#pragma once

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace yawlab::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  // `valued` options take a value, `flags` do not. Throws UsageError on anything else.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& valued,
       const std::set<std::string>& flags);
  bool Has(const std::string& name) const;
  std::string Get(const std::string& name, const std::string& fallback) const;
  bool Flag(const std::string& name) const { return flags_.count(name) > 0; }
  // --name as a whole number in [lo, hi], `fallback` when absent; UsageError otherwise.
  long long Integer(const std::string& name, long long fallback, long long lo, long long hi) const;
  bool help() const { return help_; }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  bool help_ = false;
};

// Splits "a,b,c" into its non-empty parts.
std::vector<std::string> SplitList(const std::string& s);

}  // namespace yawlab::cli
