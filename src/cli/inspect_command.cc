#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "rigcal/cli/command.h"

#include "rigcal/cli/commands.h"
#include "rigcal/io/dataset.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/util/error.h"

namespace rigcal::cli {

int RunInspect(int argc, char** argv) {
  CLI::App app("List a dataset's cameras, frames and target; report frames missing in some cameras.",
               "rigcal inspect");
  std::string dataset_dir, target_path;
  app.add_option("DATASET", dataset_dir, "dataset folder (cam0/, cam1/, ... or left*/right* images)")
      ->required();
  app.add_option("--target", target_path, "target.yaml (default: DATASET/target.yaml)");
  ParseArgs(app, argc, argv);

  const Dataset dataset = DiscoverDataset(dataset_dir);
  std::cout << dataset.Summary();
  if (target_path.empty()) target_path = dataset.target_yaml_path;
  if (target_path.empty()) {
    std::cout << "target: none (no target.yaml in the dataset; pass --target FILE)\n";
    return 0;
  }
  const TargetSet targets = ReadTargetYaml(target_path);
  std::cout << "target: " << target_path << "\n";
  for (const Board& board : targets.boards()) {
    std::cout << "  " << board.Description() << "\n";
  }
  return 0;
}

}  // namespace rigcal::cli
