#include "cli/args.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "model/io/json_reader.h"  // NearestName

namespace yawlab::cli {

namespace {

constexpr size_t kHelpWidth = 100;  // columns of the --help text
constexpr size_t kNameColumn = 24;  // where an option's description starts

// `text` with each of its lines broken at spaces to at most `width` columns; the lines after the
// first of a broken line start with `indent` spaces.
std::string Wrap(const std::string& text, size_t width, size_t indent) {
  std::string out;
  std::istringstream lines(text);
  std::string line;
  bool first_line = true;
  while (std::getline(lines, line)) {
    if (!first_line) out += '\n';
    first_line = false;
    size_t column = 0;
    std::istringstream words(line);
    std::string word;
    bool first_word = true;
    while (words >> word) {
      if (!first_word && column + 1 + word.size() > width) {
        out += '\n' + std::string(indent, ' ');
        column = indent;
      } else if (!first_word) {
        out += ' ';
        ++column;
      }
      out += word;
      column += word.size();
      first_word = false;
    }
  }
  return out;
}

// One usage line: `prefix` and `synopsis` broken only between its [...] groups, the continuation
// lines aligned after `prefix`.
std::string WrapUsage(const std::string& prefix, const std::string& synopsis, size_t width) {
  std::vector<std::string> groups{""};
  int depth = 0;
  for (char c : synopsis) {
    if (c == ' ' && depth == 0) {
      if (!groups.back().empty()) groups.emplace_back();
      continue;
    }
    depth += c == '[' ? 1 : c == ']' ? -1 : 0;
    groups.back() += c;
  }
  std::string out = prefix;
  size_t column = prefix.size();
  for (const std::string& g : groups) {
    if (g.empty()) continue;
    if (column > prefix.size() && column + 1 + g.size() > width) {
      out += '\n' + std::string(prefix.size(), ' ');
      column = prefix.size();
    } else if (column > prefix.size()) {
      out += ' ';
      ++column;
    }
    out += g;
    column += g.size();
  }
  return out;
}

// --help's layout: the usage lines, the description, the options, the footer; every paragraph
// wrapped to kHelpWidth columns.
class HelpFormatter : public CLI::Formatter {
 public:
  explicit HelpFormatter(const VerbSpec* spec) : spec_(spec) { column_width(kNameColumn); }

  std::string make_help(const CLI::App* app, std::string, CLI::AppFormatMode mode) const override {
    std::string out;
    const std::string lead = "yawlab " + spec_->verb;
    for (size_t i = 0; i < spec_->usage.size(); ++i) {
      const std::string prefix = std::string(i == 0 ? "usage: " : "       ") + lead + " ";
      out += WrapUsage(prefix, spec_->usage[i], kHelpWidth) + "\n";
    }
    if (!spec_->description.empty()) out += "\n" + Wrap(spec_->description, kHelpWidth, 0) + "\n";
    out += make_groups(app, mode);
    if (!spec_->footer.empty()) out += "\n" + Wrap(spec_->footer, kHelpWidth, 0) + "\n";
    return out;
  }

  std::string make_option_desc(const CLI::Option* opt) const override {
    return Wrap(opt->get_description(), kHelpWidth - kNameColumn, 0);
  }

 private:
  const VerbSpec* spec_;
};

// The verb's options as a CLI11 app; `options` receives each valued option (and flag) by name.
std::unique_ptr<CLI::App> MakeApp(const VerbSpec& spec,
                                  std::map<std::string, CLI::Option*>* options) {
  auto app = std::make_unique<CLI::App>("", "yawlab " + spec.verb);
  app->set_help_flag();  // --help is handled before CLI11 sees the arguments
  app->formatter(std::make_shared<HelpFormatter>(&spec));
  app->option_defaults()->group("options");
  for (const OptionSpec& o : spec.options) {
    CLI::Option* opt = nullptr;
    if (o.value.empty()) {
      opt = app->add_flag("--" + o.name, o.help);
    } else {
      opt = app->add_option("--" + o.name, o.help)
                ->type_name(o.value)
                ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    }
    (*options)[o.name] = opt;
  }
  app->add_flag("-h,--help", "this help");
  return app;
}

const OptionSpec* Find(const VerbSpec& spec, const std::string& name) {
  for (const OptionSpec& o : spec.options) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

}  // namespace

std::set<std::string> VerbSpec::Valued() const {
  std::set<std::string> out;
  for (const OptionSpec& o : options) {
    if (!o.value.empty()) out.insert(o.name);
  }
  return out;
}

std::set<std::string> VerbSpec::Flags() const {
  std::set<std::string> out;
  for (const OptionSpec& o : options) {
    if (o.value.empty()) out.insert(o.name);
  }
  return out;
}

std::string VerbSpec::Help() const {
  std::map<std::string, CLI::Option*> options_by_name;
  return MakeApp(*this, &options_by_name)->help();
}

Args::Args(const std::vector<std::string>& argv, const VerbSpec& spec) {
  // Each option and its value become one `--name=value` argument, so that CLI11 takes the value
  // as it is, even when it starts with '-'.
  std::vector<std::string> tokens;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
    std::string name = a.substr(2);
    const size_t eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) name = name.substr(0, eq);
    for (const auto& [old_name, new_name] : spec.renamed) {
      if (name == old_name) {
        throw UsageError("option --" + old_name + " is now --" + new_name + " (docs/cli.md)");
      }
    }
    const OptionSpec* option = Find(spec, name);
    if (option == nullptr) {
      std::string valid;
      for (const OptionSpec& o : spec.options) valid += " --" + o.name;
      std::vector<std::string> names;
      for (const OptionSpec& o : spec.options) names.push_back(o.name);
      const std::string nearest = NearestName(name, names);
      throw UsageError("unknown option '" + a + "' (valid:" + valid + " --help)" +
                       (nearest.empty() ? "" : "; did you mean --" + nearest + "?"));
    }
    if (option->value.empty()) {
      if (inline_value) throw UsageError("option --" + name + " is a flag and takes no value");
      tokens.push_back("--" + name);
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= argv.size()) throw UsageError("option --" + name + " needs a value");
      tokens.push_back("--" + name + "=" + argv[++i]);
    } else {
      tokens.push_back(a);
    }
  }
  std::map<std::string, CLI::Option*> options;
  const std::unique_ptr<CLI::App> app = MakeApp(spec, &options);
  std::reverse(tokens.begin(), tokens.end());  // CLI11 takes a vector last argument first
  try {
    app->parse(tokens);
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  for (const auto& [name, opt] : options) {
    if (opt->count() == 0) continue;
    if (Find(spec, name)->value.empty()) {
      flags_.insert(name);
    } else {
      values_[name] = opt->as<std::string>();
    }
  }
}

bool Args::Has(const std::string& name) const { return values_.count(name) > 0; }

std::string Args::Get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

long long Args::Integer(const std::string& name, long long fallback, long long lo,
                        long long hi) const {
  if (!Has(name)) return fallback;
  const std::string v = Get(name, "");
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || x < lo || x > hi) {
    throw UsageError("--" + name + " needs a whole number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + v + "'");
  }
  return x;
}

double Args::Number(const std::string& name, double fallback, double lo, double hi) const {
  if (!Has(name)) return fallback;
  const std::string v = Get(name, "");
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno != 0 || !(x >= lo && x <= hi)) {
    throw UsageError("--" + name + ": expected a number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + v + "'");
  }
  return x;
}

bool Args::Plots(bool fallback) const {
  if (Flag("plots") && Flag("no-plots")) throw UsageError("give --plots or --no-plots, not both");
  return Flag("plots") ? true : Flag("no-plots") ? false : fallback;
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

double ParseNumber(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    throw UsageError("--" + option + ": expected a number, got '" + text + "'");
  }
  return v;
}

std::vector<OptionSpec> Joined(std::vector<OptionSpec> a, const std::vector<OptionSpec>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<OptionSpec> PlotOptions(bool default_on) {
  return {{"plots", "",
           std::string("render the PNG plots with gnuplot") + (default_on ? " (the default)" : "")},
          {"no-plots", "", std::string("no PNG plots") + (default_on ? "" : " (the default)")}};
}

}  // namespace yawlab::cli
