// run_isolated: a reader in a child process whose crash, hang, memory hunger or stray exception
// becomes one Error naming the file, and the results that cross the process boundary.
#include "core/error.hpp"
#include "geometry/constructors.hpp"
#include "geometry/io/isolated_reader.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <memory>
#include <vector>

using namespace mortise;

namespace {

/// The message of the Error that `f` throws ("" if none).
template <class F> std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(IsolatedReader, ReturnsTheChildsResult) {
  EXPECT_EQ(run_isolated("a.msh", "gmsh", [] { return std::string("result\0bytes", 12); }),
            std::string("result\0bytes", 12));
}

TEST(IsolatedReader, ACrashAHangAndStrayExceptionsBecomeErrorsNamingTheFile) {
  EXPECT_EQ(error_of([] {
              run_isolated("a.msh", "gmsh", []() -> std::string { throw Error("a.msh: bad"); });
            }),
            "a.msh: bad");
  const std::string crash = error_of([] {
    run_isolated("b.step", "OpenCASCADE", []() -> std::string {
      std::raise(SIGSEGV);
      return "";
    });
  });
  EXPECT_NE(crash.find("b.step: OpenCASCADE crashed reading the file (Segmentation fault)"),
            std::string::npos)
      << crash;
  const std::string hang = error_of([] {
    run_isolated("c.brep", "OpenCASCADE",
                 []() -> std::string {
                   volatile long spins = 0;
                   for (;;) // a reader that never returns
                     spins = spins + 1;
                 },
                 {1.0, 0});
  });
  EXPECT_NE(hang.find("c.brep: OpenCASCADE took longer than 1 s"), std::string::npos) << hang;
  const std::string odd =
      error_of([] { run_isolated("d.msh", "gmsh", []() -> std::string { throw 42; }); });
  EXPECT_NE(odd.find("d.msh: gmsh failed on the file: an exception of unknown type"),
            std::string::npos)
      << odd;
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(IsolatedReader, AMemoryLimitStopsAReaderThatWillNotStop) {
  const std::string hungry = error_of([] {
    run_isolated("e.msh", "gmsh",
                 []() -> std::string {
                   std::vector<std::unique_ptr<char[]>> blocks;
                   for (;;) {
                     blocks.emplace_back(new char[1 << 24]);
                     blocks.back()[0] = 1;
                   }
                 },
                 {60.0, std::size_t(1) << 30});
  });
  EXPECT_NE(hungry.find("e.msh: gmsh needs more than 1.0 GiB of memory"), std::string::npos)
      << hungry;
}
#endif

TEST(IsolatedReader, PatchesCrossTheProcessBoundaryExactly) {
  const MultiPatch shell = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
  std::vector<NurbsPatch> patches;
  std::vector<std::string> notes;
  deserialize_patches(
      run_isolated("s.step", "OpenCASCADE", [&] { return serialize(shell.patches, {"a note"}); }),
      patches, notes);
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_EQ(patches[0].control_points(), shell.patches[0].control_points());
  EXPECT_EQ(patches[0].weights(), shell.patches[0].weights());
  EXPECT_EQ(patches[0].knot_vector(2), shell.patches[0].knot_vector(2));
  EXPECT_EQ(notes, std::vector<std::string>{"a note"});
  // damaged bytes are an error, not a crash
  EXPECT_THROW(deserialize_patches(std::string("\x05\x00", 2), patches, notes), Error);
}
