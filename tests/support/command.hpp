#pragma once
// Running the mortise executable from a test, in a directory of the test's own.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace mortise::test {

struct CommandResult {
  int status;         ///< the exit status, or -1 if the process did not exit
  std::string output; ///< stdout and stderr together
};

/// Runs a shell command and collects what it prints.
inline CommandResult run_command(const std::string& shell_command) {
  const std::string command = shell_command + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe))
    output += buffer;
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

/// Runs `mortise ARGUMENTS` (MORTISE_BINARY) and collects what it prints.
inline CommandResult run_mortise(const std::string& arguments) {
  return run_command(std::string(MORTISE_BINARY) + " " + arguments);
}

/// A fixture with an empty directory per test (`prefix`_PID_TEST), removed after it.
class InTemporaryDirectory : public ::testing::Test {
protected:
  explicit InTemporaryDirectory(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          (prefix_ + "_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;

private:
  std::string prefix_;
};

} // namespace mortise::test
