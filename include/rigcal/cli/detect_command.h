// `rigcal detect DATASET [--target FILE] --out DIR [--draw] [--threads N]
//                [--tag-border 0|1|2] [--verbose]`
//
// Detects the target's boards in every image of the dataset (in parallel,
// one detector per thread) and writes the observations:
//   DIR/cam0.csv, DIR/cam1.csv, ...   one file per camera (detection/observation_io.h),
//                                     each written atomically
//   DIR/draw/<camera>/<frame>.png     with --draw: the image with its corners and ids
// Unreadable images (zero bytes, truncated, not an image, or a size other
// than the one most of the camera's images have) are skipped with a warning
// naming each, and counted in the summary. Checkerboards whose orientation
// is ambiguous (rows + cols even) are reconciled across cameras
// (ResolveCheckerboardOrientations) before anything is written.
// Progress goes to stderr: a bar on a terminal, plain lines otherwise.
#pragma once

namespace rigcal::cli {

// argv[0] is "detect". Returns the exit status (ExitCode); throws InputError
// for bad input and CLI::Error for bad usage (see cli/command.h).
int RunDetect(int argc, char** argv);

}  // namespace rigcal::cli
