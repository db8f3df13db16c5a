// `rigcal render SCENE.yaml --out DATASET [--frames N] [--threads N] [--force]`:
// renders a synthetic dataset with ground truth (render/render_dataset.h).
#pragma once

namespace rigcal::cli {

// argv[0] is "render". Returns the exit status (ExitCode); throws InputError
// for bad input and CLI::Error for bad usage (see cli/command.h).
int RunRender(int argc, char** argv);

}  // namespace rigcal::cli
