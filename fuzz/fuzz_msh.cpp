// The .msh path as every command takes it: gmsh's reader in its child process (a crash or hang
// of gmsh there is an Error, not a finding), the mesh back across the process boundary, and
// what `info` computes of it.
#include "fuzz/fuzz_common.hpp"
#include "geometry/io/gmsh_mesh.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mortise;
  static const std::string path = [] {
    std::string name =
        (std::filesystem::temp_directory_path() / "mortise-fuzz-XXXXXX.msh").string();
    const int fd = ::mkstemps(name.data(), 4);
    if (fd >= 0)
      ::close(fd);
    return name;
  }();
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  try {
    const LagrangeMesh mesh = read_msh(path);
    (void)mesh_statistics(mesh);
  } catch (const Error&) {
  }
  return 0;
}
