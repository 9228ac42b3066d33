#pragma once
// mortise analyze SCENE: runs a scene file and writes its results.

#include <functional>

namespace CLI {
class App;
} // namespace CLI

namespace mortise {

void add_analysis_command(CLI::App& app, std::function<int()>& run);

} // namespace mortise
