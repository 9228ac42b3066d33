// mortise: isogeometric contact mechanics, from CAD-like NURBS geometry to contact analysis.
//
// This file wires the command line together; the work happens in the libraries. Every
// mortise::Error is printed as one line "mortise: error: ..." and the exit status is 1.

#include "cli/analysis_command.hpp"
#include "cli/exchange_commands.hpp"
#include "cli/geometry_commands.hpp"
#include "geometry/error.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"mortise: exact NURBS geometry, refinement and isogeometric contact analysis"};
  app.require_subcommand(1);
  std::function<int()> run;
  mortise::add_geometry_commands(app, run);
  mortise::add_exchange_commands(app, run);
  mortise::add_analysis_command(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return run ? run() : 0;
  } catch (const mortise::Error& e) {
    std::cerr << "mortise: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "mortise: internal error: " << e.what() << "\n";
    return 2;
  }
}
