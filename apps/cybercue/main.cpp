// cybercue: one executable, subcommands registered in their own files.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "command.h"
#include "cybercue/error.h"

namespace cybercue::app {
std::vector<CommandSpec>& Registry() {
  static std::vector<CommandSpec> registry;
  return registry;
}
}  // namespace cybercue::app

int main(int argc, char** argv) {
  using namespace cybercue::app;
  CLI::App app{"cybercue: motion-cueing and tracking-task engine with an offline pilot-model identifier"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("cybercue ") + CYBERCUE_VERSION);

  auto& reg = Registry();
  std::sort(reg.begin(), reg.end(), [](const CommandSpec& a, const CommandSpec& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, Action>> actions;
  for (auto& spec : reg) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.description);
    actions.emplace_back(sub, spec.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const cybercue::InputError& e) {
    std::fprintf(stderr, "cybercue: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cybercue: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
