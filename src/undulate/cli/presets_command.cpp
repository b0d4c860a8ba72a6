#include <iostream>
#include <memory>

#include "undulate/cli/command.hpp"
#include "undulate/core/error.hpp"
#include "undulate/mechanics_io/presets.hpp"

namespace undulate::cli {

Command presets_command() {
  return {
      "presets", "list the built-in models; `presets show NAME` prints one as editable TOML",
      [](CLI::App& app, const GlobalOptions&) {
        auto name = std::make_shared<std::string>();
        CLI::App* show = app.add_subcommand("show", "print a preset as a TOML model file");
        show->add_option("NAME", *name, "preset name")->required();
        return [name, show] {
          const auto& presets = mechanics_io::model_presets();
          if (!show->parsed()) {
            for (const auto& p : presets) std::cout << p.name << "\t" << p.description << '\n';
            return;
          }
          for (const auto& p : presets) {
            if (p.name == *name) {
              std::cout << p.toml;
              return;
            }
          }
          throw InputError("presets show " + *name + ": no such preset (see `undulate presets`)");
        };
      }};
}

}  // namespace undulate::cli
