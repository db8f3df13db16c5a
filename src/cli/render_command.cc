#include "rigcal/cli/render_command.h"

#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "rigcal/cli/command.h"

#include "rigcal/render/render_dataset.h"
#include "rigcal/render/scene.h"
#include "rigcal/util/error.h"

namespace rigcal::cli {

int RunRender(int argc, char** argv) {
  CLI::App app("Render a synthetic rig dataset (images + ground truth) from a scene file.\n"
               "Output layout: see include/rigcal/render/render_dataset.h and test_images/README.md.",
               "rigcal render");
  std::string scene_path, out_dir;
  RenderOptions options;
  app.add_option("scene", scene_path, "scene YAML file (include/rigcal/render/scene.h)")->required();
  app.add_option("--out", out_dir, "dataset folder to write")->required();
  app.add_option("--frames", options.max_frames, "render only the first N frames (0: all)");
  app.add_option("--threads", options.num_threads, "worker threads over frames (0: all cores)");
  app.add_flag("--force", options.overwrite, "replace the images and ground truth of an existing dataset");
  ParseArgs(app, argc, argv);
  options.Check();
  const Scene scene = ReadSceneYaml(scene_path);
  const RenderSummary summary = RenderDataset(scene, options, out_dir);
  std::cout << "rigcal render: " << summary.BriefReport() << " -> " << out_dir << "\n";
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace rigcal::cli
