#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "rigcal/cli/command.h"

#include "rigcal/cli/commands.h"
#include "rigcal/io/target_yaml.h"

namespace rigcal::cli {

int RunBoard(int argc, char** argv) {
  CLI::App app("Print the boards of a Kalibr target.yaml and their corner coordinates.",
               "rigcal board");
  std::string target_path;
  bool print_corners = false;
  app.add_option("TARGET", target_path, "target.yaml (Kalibr format, or a targets: list)")
      ->required();
  app.add_flag("--corners", print_corners, "list every corner id with its board coordinates");
  ParseArgs(app, argc, argv);

  const TargetSet targets = ReadTargetYaml(target_path);
  for (const Board& board : targets.boards()) {
    const Eigen::Vector2d size = board.Size();
    std::printf("%s\n  %d corners, pattern %.1f x %.1f mm\n", board.Description().c_str(),
                board.NumCorners(), 1e3 * size.x(), 1e3 * size.y());
    if (!print_corners) continue;
    std::printf("  %8s %10s %10s %10s   (metres, board frame)\n", "corner", "x", "y", "z");
    for (const auto& [id, point] : board.corners()) {
      std::printf("  %8d %10.6f %10.6f %10.6f\n", id, point.x(), point.y(), point.z());
    }
  }
  return 0;
}

}  // namespace rigcal::cli
