// The command-line parser shared by every kpaccel command: a command declares its positional
// arguments and flags once (CommandSpec); Args parses against it and rejects unknown flags,
// missing values and bad numbers with one line; HelpText prints the truth from the same spec.
// RunSubcommand dispatches a command with subcommands (map, scene, draw) to the one named.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace kpa::cli {

// The keypoints a frame every command asks the backend for unless --features says otherwise
// (detect, depth, map build, localize; demo's fixed scene uses 2000). The library's own default
// (Params::features, 500) is cv::ORB's, for the golden contract.
constexpr int kDefaultFeatures = 1000;

// An error in what the user typed: main prints "kpaccel <command>: <message>" and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Flag {
  std::string name;   // without the dashes: "levels" is given as --levels n or --levels=n
  std::string value;  // placeholder of the value in help ("n", "FILE.yml")
  std::string help;   // what it does, what is allowed, the default; '\n' starts a further line
};

struct CommandSpec {
  std::string name;        // "detect"
  std::string positional;  // usage of the positional arguments, e.g. "IMAGE"; empty for none
  int min_positional = 0;
  int max_positional = 0;
  std::string description;  // what the command does (may span lines)
  std::vector<Flag> flags;  // --help (-h) is always accepted and not listed here
  std::string footer;       // exit codes, examples; may be empty
};

class Args {
 public:
  // Throws UsageError for an unknown flag, a flag without its value, a flag given twice, or a
  // wrong number of positional arguments (not checked when --help is given).
  Args(const CommandSpec& spec, const std::vector<std::string>& args);

  bool help() const { return help_; }
  const std::vector<std::string>& positional() const { return positional_; }
  bool Has(const std::string& flag) const { return values_.count(flag) > 0; }

  // The flag's value, or `fallback` when it was not given.
  std::string String(const std::string& flag, const std::string& fallback) const;
  // The flag's value as a decimal integer, or `fallback`; throws UsageError when the value is
  // not an integer ("--levels must be an integer, got 'x'"). Ranges are the caller's to check.
  int Int(const std::string& flag, int fallback) const;
  // The flag's value as a finite decimal number, or `fallback`; throws UsageError otherwise
  // ("--baseline must be a number, got 'x'"). Ranges are the caller's to check.
  double Double(const std::string& flag, double fallback) const;

 private:
  bool help_ = false;
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
};

// Usage line, description, flags and footer of a command, as --help prints them.
std::string HelpText(const CommandSpec& spec);

// "a, b, c": a list of names as help texts print it.
std::string Join(const std::vector<std::string>& names);

// A subcommand of a command that has them (`kpaccel map build`): its name and its Run.
struct Subcommand {
  const char* name;
  int (*run)(const std::vector<std::string>& args);
};

// Runs the subcommand args[0] names with the arguments after it and returns its exit code; for
// --help (-h) prints `usage` and returns 0. Throws UsageError when args is empty ("needs a
// subcommand: a, b or c") or args[0] is none of `subcommands` ("unknown subcommand 'x';
// subcommands: a, b, c"). `subcommands` holds at least one.
int RunSubcommand(const std::vector<std::string>& args, const std::string& usage,
                  const std::vector<Subcommand>& subcommands);

}  // namespace kpa::cli
