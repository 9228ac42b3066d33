// The output folder that a run owns (analysis/io/output_folder.hpp), tried as users on a shared
// machine do: a folder mortise did not write, two runs into one folder, a file-size limit, a
// killed run, out of memory; and the limits every spelling of an option must hold.
#include "support/command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <set>
#include <sys/file.h>
#include <thread>

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

using mortise::test::CommandResult;

const std::string stretch = std::string(MORTISE_SAMPLES_DIR) + "/stretch/stretch.json";

class OutputFolder : public mortise::test::InTemporaryDirectory {
protected:
  OutputFolder() : InTemporaryDirectory("mortise_output_folder") {}
  std::string path(const std::string& name) const { return (dir / name).string(); }

  /// Starts `mortise ARGUMENTS` in the background (its output discarded); returns its pid.
  static pid_t start(const std::vector<std::string>& arguments) {
    const pid_t child = fork();
    if (child == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
      std::vector<char*> argv{const_cast<char*>(MORTISE_BINARY)};
      for (const std::string& a : arguments)
        argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(MORTISE_BINARY, argv.data());
      _exit(127);
    }
    return child;
  }
  static int wait_for(pid_t child) {
    int status = 0;
    waitpid(child, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  /// Waits (up to a minute: the sanitizer build is slow) until `file` exists.
  static bool appears(const std::string& file) {
    for (int k = 0; k < 600 && !fs::exists(file); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return fs::exists(file);
  }
  /// The names of the folder's manifest (its signature line left out).
  static std::set<std::string> manifest(const std::string& folder) {
    std::ifstream in(folder + "/manifest.txt");
    std::set<std::string> names;
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "# mortise manifest 1");
    while (std::getline(in, line))
      names.insert(line);
    return names;
  }
  /// The folder's files but mortise's own dot files.
  static std::set<std::string> present(const std::string& folder) {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder))
      if (!entry.path().filename().string().starts_with(".mortise"))
        names.insert(entry.path().filename().string());
    return names;
  }
  static bool has_temporaries(const std::string& folder) {
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.path().filename().string().find(".tmp-") != std::string::npos)
        return true;
    return false;
  }
  static Json summary(const std::string& folder) {
    std::ifstream in(folder + "/summary.json");
    return Json::parse(in);
  }
};

} // namespace

TEST_F(OutputFolder, AManifestThatMortiseDidNotWriteCostsNoFile) {
  const std::string folder = path("folder");
  fs::create_directories(folder);
  std::ofstream(folder + "/manifest.txt") << "notes.txt\n";
  std::ofstream(folder + "/notes.txt") << "mine\n";
  const CommandResult r = mortise::test::run_mortise("analyze " + stretch + " -q -o " + folder);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("holds files that mortise did not write (manifest.txt, notes.txt)"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(folder + "/notes.txt"));
  std::ifstream in(folder + "/manifest.txt");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "notes.txt\n");
  EXPECT_FALSE(fs::exists(folder + "/summary.json"));
}

TEST_F(OutputFolder, ASecondRunIntoTheFolderIsRefusedAtOnceNamingTheFirst) {
  const std::string folder = path("shared");
  const pid_t first = start({"analyze", stretch, "-q", "--set", "steps=400", "-o", folder});
  ASSERT_TRUE(appears(folder + "/cube_0002.vtu"));
  const auto started = std::chrono::steady_clock::now();
  const CommandResult second =
      mortise::test::run_mortise("analyze " + stretch + " -q --set steps=2 -o " + folder);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(second.status, 1) << second.output;
  EXPECT_NE(second.output.find("another run of mortise (pid " + std::to_string(first) +
                               ": mortise analyze"),
            std::string::npos)
      << second.output;
  EXPECT_LT(seconds, 30.0); // (refused before it solves: the sanitizer build starts slowly)
  kill(first, SIGINT);
  EXPECT_EQ(wait_for(first), 130);
  // The first run's folder is whole: every file its series lists, none of the second's.
  const Json s = summary(folder);
  EXPECT_EQ(s["status"], "interrupted");
  const int converged = static_cast<int>(s["steps"].size());
  for (int k = 0; k <= converged; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/cube_%04d.vtu", k);
    EXPECT_TRUE(fs::exists(folder + name)) << name;
  }
  EXPECT_EQ(manifest(folder), present(folder));
}

TEST_F(OutputFolder, AHeldLockIsNamedOrWaitedFor) {
  // The lock held by this process (as another run would hold it): refused with the holder's
  // line; with --wait, the run starts once the lock is released.
  const std::string folder = path("held");
  fs::create_directories(folder);
  const int lock = ::open((folder + "/.mortise.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(lock, 0);
  ASSERT_EQ(flock(lock, LOCK_EX), 0);
  ASSERT_EQ(::write(lock, "4242: mortise analyze other.json\n", 33), 33);
  const CommandResult refused =
      mortise::test::run_mortise("analyze " + stretch + " -q -o " + folder);
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("(pid 4242: mortise analyze other.json) is writing into this "
                                "folder; wait for it (--wait)"),
            std::string::npos)
      << refused.output;
  const pid_t waiting = start({"analyze", stretch, "-q", "--wait", "-o", folder});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_FALSE(fs::exists(folder + "/summary.json")); // still waiting
  ::close(lock);
  EXPECT_EQ(wait_for(waiting), 0);
  EXPECT_EQ(summary(folder)["status"], "converged");
}

TEST_F(OutputFolder, AFileSizeLimitIsAnErrorNamingTheFileAndLeavesNoTemporary) {
  const std::string folder = path("limited");
  const CommandResult r = mortise::test::run_command(
      "ulimit -f 16; " + std::string(MORTISE_BINARY) + " analyze " + stretch + " -q -o " + folder);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("mortise: error: " + folder + "/"), std::string::npos) << r.output;
  EXPECT_FALSE(has_temporaries(folder));
}

TEST_F(OutputFolder, AfterAKilledRunTheRerunLeavesOnlyItsOwnFiles) {
  const std::string folder = path("killed");
  const pid_t first = start({"analyze", stretch, "-q", "--set", "steps=400", "-o", folder});
  ASSERT_TRUE(appears(folder + "/cube_0004.vtu"));
  kill(first, SIGKILL);
  wait_for(first);
  const CommandResult rerun =
      mortise::test::run_mortise("analyze " + stretch + " -q --set steps=2 -o " + folder);
  ASSERT_EQ(rerun.status, 0) << rerun.output;
  EXPECT_EQ(manifest(folder), present(folder));
  EXPECT_FALSE(fs::exists(folder + "/cube_0004.vtu"));
  EXPECT_FALSE(has_temporaries(folder));
}

TEST_F(OutputFolder, ThePreviousResultsStayUntilTheNewRunHasItsFirst) {
  // A rerun whose first step fails (one Newton iteration allowed, no cutback) keeps the earlier
  // run's results; the manifest lists both runs' files.
  const std::string folder = path("kept");
  ASSERT_EQ(mortise::test::run_mortise("analyze " + stretch + " -q -o " + folder).status, 0);
  const CommandResult r = mortise::test::run_mortise(
      "analyze " + stretch +
      " -q --set solver.max_iterations=1 --set solver.max_cutbacks=0 --set "
      "solver.max_relaxation_iterations=0 -o " +
      folder);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(fs::exists(folder + "/cube_0005.vtu"));
  EXPECT_EQ(summary(folder)["status"], "failed");
  EXPECT_EQ(manifest(folder), present(folder));
}

TEST_F(OutputFolder, EveryWriteFailureEndsWithAStatus) {
  // A write that fails at 8 points of a 5-step run (file-size limits from 2 KiB up, 512-byte
  // blocks): every run exits 1 with an error line, and summary.json says "failed" or the last
  // line says why it could not be written; no temporary is left.
  for (int k = 0; k < 8; ++k) {
    const int blocks = 4 + 30 * k;
    const std::string folder = path("full_" + std::to_string(k));
    const CommandResult r = mortise::test::run_command("ulimit -f " + std::to_string(blocks) +
                                                       "; " + std::string(MORTISE_BINARY) +
                                                       " analyze " + stretch + " -q -o " + folder);
    if (r.status == 0)
      continue; // (the limit held every file)
    EXPECT_EQ(r.status, 1) << blocks << " blocks: " << r.output;
    EXPECT_NE(r.output.find("mortise: error: "), std::string::npos) << r.output;
    const bool failed =
        fs::exists(folder + "/summary.json") && summary(folder)["status"] == "failed";
    EXPECT_TRUE(failed || r.output.find("summary.json could not be written (") != std::string::npos)
        << blocks << " blocks: " << r.output;
    EXPECT_FALSE(has_temporaries(folder)) << blocks << " blocks";
  }
}

TEST_F(OutputFolder, AFullDiskAtAnyPointEndsWithAStatus) {
  // The disk full at 20 points of a 5-step run (a tmpfs of 20 sizes: needs the right to mount;
  // skipped without): every run exits 1 with an error line, and summary.json says "failed",
  // written into the reserve the run gives up for it, or the last line says why it could not.
  const fs::path disk = dir / "disk";
  fs::create_directories(disk);
  if (mortise::test::run_command("mount -t tmpfs -o size=64k tmpfs " + disk.string()).status != 0)
    GTEST_SKIP() << "no tmpfs can be mounted here";
  mortise::test::run_command("umount " + disk.string());
  for (int k = 0; k < 20; ++k) {
    const int kib = 264 + 8 * k; // the reserve (256 KiB) and up to 160 KiB of results
    struct Unmount { // (also when an assertion ends the test: TearDown removes the folder)
      std::string disk;
      ~Unmount() { mortise::test::run_command("umount " + disk); }
    } unmount{disk.string()};
    ASSERT_EQ(mortise::test::run_command("mount -t tmpfs -o size=" + std::to_string(kib) +
                                         "k tmpfs " + disk.string())
                  .status,
              0);
    const std::string folder = (disk / "out").string();
    const CommandResult r = mortise::test::run_mortise("analyze " + stretch + " -q -o " + folder);
    if (r.status != 0) {
      EXPECT_EQ(r.status, 1) << kib << " KiB: " << r.output;
      EXPECT_NE(r.output.find("mortise: error: "), std::string::npos) << r.output;
      const bool failed =
          fs::exists(folder + "/summary.json") && summary(folder)["status"] == "failed";
      EXPECT_TRUE(failed ||
                  r.output.find("summary.json could not be written (") != std::string::npos)
          << kib << " KiB: " << r.output;
      EXPECT_FALSE(has_temporaries(folder)) << kib << " KiB";
    }
  }
}

TEST_F(OutputFolder, LimitsHoldForEverySpelling) {
  const std::string shell = path("shell.json");
  ASSERT_EQ(mortise::test::run_mortise("create sphere-shell -o " + shell).status, 0);
  struct Case {
    std::string arguments, message;
  };
  const std::vector<Case> cases = {
      {"refine " + shell + " --grade u=max:1000000000:0.75:0.1 -o " + path("a.json"),
       "--grade u=max:1000000000:0.75:0.1: 1000000000 elements, more than"},
      {"refine " + shell + " --grade u=max:100000000:0.75:0.1 -o " + path("a.json"),
       "control points, more than the"},
      {"refine " + shell + " --grade u=max:40:geometric:0.01 -o " + path("a.json"),
       "more than 1e12 times smaller"},
      {"analyze " + stretch + " --set 'bodies[18446744073709551616].name=x' -o " + path("b"),
       "bodies has 1 entries"},
      {"analyze " + stretch + " --max-memory nan -o " + path("c"), "expected a finite number > 0"},
      {"analyze " + stretch + " --max-control-points inf -o " + path("c"),
       "expected a finite number > 0"},
      {"analyze " + stretch + " -o ''", "the output folder must not be empty"},
      {"analyze " + stretch + " --set steps.=1 -o " + path("d"), "an empty key in the path"},
  };
  for (const Case& c : cases) {
    const auto started = std::chrono::steady_clock::now();
    const CommandResult r = mortise::test::run_mortise(c.arguments);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    EXPECT_EQ(r.status, 1) << c.arguments << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.arguments << "\n" << r.output;
    EXPECT_LT(seconds, 10.0) << c.arguments;
  }
}

TEST_F(OutputFolder, AnAbsurdWeightIsRefusedOnReadingNamingTheEntry) {
  const std::string curve = path("weight.json");
  std::ofstream(curve) << R"({"mortise_geometry": 1, "patches": [{"degrees": [1],
    "knots": [[0, 0, 1, 1]], "control_points": [[0, 0, 0], [1, 0, 0]], "weights": [1, 1e308]}]})";
  const CommandResult r = mortise::test::run_mortise("info " + curve);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("weight.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("weights[1]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("must lie in [1e-100, 1e100]"), std::string::npos) << r.output;
}

#if !defined(__SANITIZE_ADDRESS__)
TEST_F(OutputFolder, RunningOutOfMemoryIsAFailedRunWithASummary) {
  // 1.5 GiB of address space for a Hertz model that needs more: exit 1, one error line, and
  // summary.json "failed". (AddressSanitizer reserves terabytes of address space: not there.)
  const std::string folder = path("oom");
  const std::string hertz = std::string(MORTISE_SAMPLES_DIR) + "/hertz/hertz.json";
  const CommandResult r = mortise::test::run_command(
      "ulimit -v 1500000; " + std::string(MORTISE_BINARY) + " analyze " + hertz +
      " -q --threads 1 --set 'bodies[0].refine.grade=[\"u=max:160:0.75:0.1\", "
      "\"w=max:40:0.75:0.1\"]' --set 'bodies[0].refine.h=[\"v=3\"]' -o " +
      folder);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("out of memory"), std::string::npos) << r.output;
  EXPECT_EQ(summary(folder)["status"], "failed");
}
#endif
