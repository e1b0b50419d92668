#include "sw/cli/args.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace kpa::cli {
namespace {

const Flag* Find(const CommandSpec& spec, const std::string& name) {
  for (const Flag& f : spec.flags)
    if (f.name == name) return &f;
  return nullptr;
}

std::string FlagList(const CommandSpec& spec) {
  std::string list;
  for (const Flag& f : spec.flags) list += (list.empty() ? "--" : ", --") + f.name;
  return list.empty() ? "none" : list;
}

}  // namespace

Args::Args(const CommandSpec& spec, const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.size() < 2 || a[0] != '-' || a == "--") {
      positional_.push_back(a);
      continue;
    }
    if (a.rfind("--", 0) != 0)
      throw UsageError("unknown option '" + a + "'; options: " + FlagList(spec) + ", --help");
    std::string name = a.substr(2), value;
    bool has_value = false;
    const size_t eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    const Flag* flag = Find(spec, name);
    if (flag == nullptr)
      throw UsageError("unknown option '--" + name + "'; options: " + FlagList(spec) + ", --help");
    if (!has_value) {
      if (i + 1 >= args.size())
        throw UsageError("--" + name + " needs a value (" + flag->value + ")");
      value = args[++i];
    }
    if (!values_.emplace(name, value).second) throw UsageError("--" + name + " is given twice");
  }
  if (help_) return;
  const int n = static_cast<int>(positional_.size());
  if (n < spec.min_positional)
    throw UsageError("missing " + spec.positional + "; usage: kpaccel " + spec.name +
                     (spec.positional.empty() ? "" : " " + spec.positional) + " [options]");
  if (n > spec.max_positional)
    throw UsageError(spec.max_positional == 0
                         ? "takes no arguments, got '" + positional_[0] + "'"
                         : "unexpected argument '" + positional_[spec.max_positional] +
                               "'; usage: kpaccel " + spec.name + " " + spec.positional +
                               " [options]");
}

std::string Args::String(const std::string& flag, const std::string& fallback) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

int Args::Int(const std::string& flag, int fallback) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  const std::string& text = it->second;
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || value < INT_MIN || value > INT_MAX)
    throw UsageError("--" + flag + " must be an integer, got '" + text + "'");
  return static_cast<int>(value);
}

double Args::Double(const std::string& flag, double fallback) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  const std::string& text = it->second;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
    throw UsageError("--" + flag + " must be a number, got '" + text + "'");
  return value;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

int RunSubcommand(const std::vector<std::string>& args, const std::string& usage,
                  const std::vector<Subcommand>& subcommands) {
  std::vector<std::string> names;
  for (const Subcommand& s : subcommands) names.push_back(s.name);
  if (args.empty()) {
    const std::vector<std::string> but_last(names.begin(), names.end() - 1);
    throw UsageError("needs a subcommand: " + Join(but_last) + (but_last.empty() ? "" : " or ") +
                     names.back());
  }
  if (args[0] == "--help" || args[0] == "-h") {
    std::fputs(usage.c_str(), stdout);
    return 0;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const Subcommand& s : subcommands)
    if (args[0] == s.name) return s.run(rest);
  throw UsageError("unknown subcommand '" + args[0] + "'; subcommands: " + Join(names));
}

std::string HelpText(const CommandSpec& spec) {
  std::string text = "usage: kpaccel " + spec.name;
  if (!spec.positional.empty()) text += " " + spec.positional;
  text += " [options]\n\n" + spec.description + "\n\noptions:\n";
  size_t width = 0;
  for (const Flag& f : spec.flags) width = std::max(width, f.name.size() + f.value.size() + 3);
  width = std::max(width, std::string("-h, --help").size());
  // A help text of several lines ('\n' between them) continues in the help column.
  auto line = [&](const std::string& left, const std::string& help) {
    std::string out = "  " + left + std::string(width + 2 - left.size(), ' ');
    for (const char c : help)
      out += c == '\n' ? "\n" + std::string(width + 4, ' ') : std::string(1, c);
    return out + "\n";
  };
  for (const Flag& f : spec.flags) text += line("--" + f.name + " " + f.value, f.help);
  text += line("-h, --help", "print this help and exit");
  if (!spec.footer.empty()) text += "\n" + spec.footer + "\n";
  return text;
}

}  // namespace kpa::cli
