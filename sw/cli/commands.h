// The kpaccel commands, one file a command (cmd_<name>.cc), listed in main.cc's command table.
// A command returns its exit code, prints --help from its CommandSpec, and reports errors by
// throwing: UsageError (exit 2) for what the user typed, any other std::exception (exit 1)
// for inputs and outputs that fail. main prints the one-line message.
//
// Adding a command: write cmd_<name>.cc defining Run<Name> (sw/cli/CMakeLists.txt picks it up),
// declare it below, and add its row {name, summary, Run<Name>} to kCommands in main.cc.
#pragma once

#include <string>
#include <vector>

namespace kpa::cli {

int RunDetect(const std::vector<std::string>& args);
int RunDemo(const std::vector<std::string>& args);
int RunDepth(const std::vector<std::string>& args);
int RunCalibrate(const std::vector<std::string>& args);
int RunMap(const std::vector<std::string>& args);
int RunLocalize(const std::vector<std::string>& args);
int RunScene(const std::vector<std::string>& args);
int RunDraw(const std::vector<std::string>& args);

}  // namespace kpa::cli
