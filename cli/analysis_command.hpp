#pragma once
// mortise analyze SCENE: runs a scene file and writes its results.

#include <CLI/CLI.hpp>

#include <functional>

namespace mortise {

void add_analysis_command(CLI::App& app, std::function<int()>& run);

} // namespace mortise
