#pragma once
// Checks of command-line option values shared by the commands (CLI11 validators).

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace mortise {

/// A finite number > 0 (CLI::PositiveNumber lets "nan" and "inf" through).
inline const CLI::Validator finite_positive(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) ||
          value <= 0.0)
        return "expected a finite number > 0, got \"" + text + "\"";
      return "";
    },
    "POSITIVE");

} // namespace mortise
