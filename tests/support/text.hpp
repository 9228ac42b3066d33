#pragma once
// Editing test inputs: one substitution in a text that must contain it.
#include <gtest/gtest.h>

#include <string>

namespace mortise::test {

/// `text` with its first `from` replaced by `to` (a test failure if there is no `from`).
inline std::string with(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

} // namespace mortise::test
