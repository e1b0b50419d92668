// Reading kpaccel's --help output in the tests of its commands (testbench/cli, depth, map).
#pragma once

#include <sstream>
#include <string>

namespace kpa::testbench {

// The help text of `flag` ("--levels") in a --help output: its line after the flag and its
// value, and the lines continuing it, without their indentation; empty when it is not listed.
inline std::string FlagHelp(const std::string& help, const std::string& flag) {
  std::istringstream in(help);
  std::string line, text;
  bool found = false;
  while (std::getline(in, line)) {
    const size_t start = line.find_first_not_of(' ');
    const bool flag_line = start == 2 && line[2] == '-';
    if (found) {
      if (start == std::string::npos || flag_line) break;
      text += "\n" + line.substr(start);
    } else if (flag_line && line.compare(2, flag.size() + 1, flag + " ") == 0) {
      const size_t value_end = line.find(' ', 2 + flag.size() + 1);
      text = line.substr(line.find_first_not_of(' ', value_end));
      found = true;
    }
  }
  return text;
}

}  // namespace kpa::testbench
