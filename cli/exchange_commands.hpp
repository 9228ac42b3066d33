#pragma once
// The exchange commands of the mortise executable: convert (NURBS and Lagrange, all formats) and
// import (CAD files).

#include <functional>

namespace CLI {
class App;
} // namespace CLI

namespace mortise {

void add_exchange_commands(CLI::App& app, std::function<int()>& run);

} // namespace mortise
