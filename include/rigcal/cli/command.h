// Shared plumbing for rigcal's subcommands: every Run* function takes the
// arguments after the subcommand name and returns a process exit status
// (rigcal::ExitCode). RunGuarded turns the exceptions that escape a command
// into one-line messages on stderr and the documented exit status:
//   InputError      -> "rigcal <cmd>: error: <file>: '<field>': <problem>", exit 2
//   CLI11 usage     -> CLI11's message, exit 2 (exit 0 for --help)
//   anything else   -> "rigcal <cmd>: internal error: ...", exit 1
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace rigcal::cli {

// app.parse(argc, argv), printing the help text to stdout for --help before
// rethrowing (RunGuarded then returns 0). Every Run* parses through this. An
// unknown flag is an InputError that names it and the closest valid flag
// ("'--thread': is not an option of 'rigcal calibrate'; did you mean '--threads'?").
void ParseArgs(CLI::App& app, int argc, char** argv);

// Every long flag of `app`, with its dashes ("--threads").
std::vector<std::string> LongFlags(const CLI::App& app);

// --tag-border 0|1|2 (detect and calibrate): the AprilGrid tags' border width in bits, 0 for
// target.yaml's tagBorderBits. CheckTagBorder throws InputError for other values.
void AddTagBorderOption(CLI::App& app, int* bits);
void CheckTagBorder(int bits);

using CommandFn = std::function<int(int argc, char** argv)>;

int RunGuarded(const std::string& command_name, const CommandFn& fn, int argc, char** argv);

}  // namespace rigcal::cli
