// The rigcal subcommands. Each takes the arguments after "rigcal" (argv[0]
// is the subcommand's name), parses them with CLI11, and returns an exit
// status (rigcal::ExitCode). Bad input is thrown as rigcal::InputError and
// turned into a one-line message by RunGuarded (command.h).
#pragma once

namespace rigcal::cli {

// rigcal inspect DATASET [--target FILE]
// Prints the dataset's layout, cameras, frames, frames missing in some
// cameras, skipped files and the target's boards.
int RunInspect(int argc, char** argv);

// rigcal board TARGET.yaml [--corners]
// Prints each board of a target file; with --corners every corner id and its
// coordinates in the board frame (metres).
int RunBoard(int argc, char** argv);

}  // namespace rigcal::cli
