// `check` and `scene-reference`: the scene format, without simulating.

#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "scene/scene_loader.hpp"
#include "scene/scene_schema.hpp"

namespace mixsph {

Command addCheckCommand(CLI::App& app) {
  struct Args {
    std::string scene;
    std::vector<std::string> sets;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("check", "Validate a scene and print it resolved, defaults included");
  cmd->add_option("scene", args->scene, "Scene file")->required();
  cmd->add_option("--set", args->sets, "Override a scene value: path=value (repeatable)");
  return {cmd, [args] {
            std::cout << resolvedScene(loadScene(args->scene, args->sets)).dump(2) << "\n";
            return 0;
          }};
}

Command addSceneReferenceCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("scene-reference", "Print the scene file reference (docs/scene-reference.md)");
  return {cmd, [] {
            std::cout << sceneReferenceMarkdown();
            return 0;
          }};
}

}  // namespace mixsph
