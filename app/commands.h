// The subcommands of `turf`, one file per group; main.cpp wires them up.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace turf {

// Each add*Commands registers subcommands; a chosen subcommand hands main()
// the function to run (so errors are reported in one place).
using SetRun = std::function<void(std::function<int()>)>;
void addBakeCommands(CLI::App& app, SetRun setRun);
void addRenderCommands(CLI::App& app, SetRun setRun);  // render, demo, view, trace
void addParityCommand(CLI::App& app, SetRun setRun);
void addTruthCommand(CLI::App& app, SetRun setRun);
void addLabCommands(CLI::App& app, SetRun setRun);  // bench, explain, study, budget
void addCompareCommands(CLI::App& app, SetRun setRun);

// The check of a --merge list. CLI11 takes the word after --merge as its
// first value even when it is an option, so "--merge -o X" would merge the
// parts "-o" and "X" and then ask for -o.
inline CLI::Validator mergeParts() {
    return CLI::Validator(
        [](std::string& v) -> std::string {
            if (v.rfind("-", 0) != 0) return "";
            return "names no part before " + v + " (give the PART folders or files after --merge)";
        },
        "PART");
}

}  // namespace turf
