// The subcommands of `turf`, one file per group; main.cpp wires them up.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace turf {

// Each add*Commands registers subcommands; a chosen subcommand hands main()
// the function to run (so errors are reported in one place).
using SetRun = std::function<void(std::function<int()>)>;
void addBakeCommands(CLI::App& app, SetRun setRun);
void addRenderCommands(CLI::App& app, SetRun setRun);
void addCompareCommands(CLI::App& app, SetRun setRun);

}  // namespace turf
