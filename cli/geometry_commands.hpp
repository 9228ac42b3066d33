#pragma once
// The geometry commands of the mortise executable: info, refine, create.

#include <functional>

namespace CLI {
class App;
} // namespace CLI

namespace mortise {

/// Adds the subcommands to `app`; each stores in `run` what to do when it was chosen.
void add_geometry_commands(CLI::App& app, std::function<int()>& run);

} // namespace mortise
