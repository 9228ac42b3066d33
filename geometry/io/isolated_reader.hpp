#pragma once
// Third-party readers that cannot take mortise down with them. gmsh and OpenCASCADE parse STEP,
// IGES, BREP and .msh files in C and C++ code that a damaged file can crash (null handles in
// OpenCASCADE's STEP translation), hang or drive out of memory. run_isolated runs such a read
// in a child process (fork) under a wall-clock and CPU time limit (alarm, RLIMIT_CPU) and a
// memory limit (RLIMIT_AS); the child hands its result back through a temporary file made with
// mkstemp. A crash, a hang, an exhausted limit or an exception of any type in the child becomes
// one Error naming the file; the parent's state is never touched by the reader.
//
// The results cross the process boundary as bytes (byte_stream.hpp): serialize / deserialize
// below for the NURBS surfaces of the CAD readers, gmsh_mesh.hpp's for what gmsh reads of a .msh.

#include "geometry/nurbs_patch.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace mortise {

struct IsolationLimits {
  /// Wall clock and CPU seconds; 0: 10 s plus 10 s per MB of the file (a damaged file that
  /// hangs its reader is stopped within seconds, a large sound one has its time).
  double seconds = 0.0;
  /// Address space of the child in bytes; 0: half the machine's physical memory. (Not applied
  /// in a build with AddressSanitizer, whose shadow memory needs terabytes of address space.)
  std::size_t bytes = 0;
};

/// Runs `work` in a child process under `limits` and returns the bytes it returned. `file` and
/// `reader` ("gmsh", "OpenCASCADE") name what failed in the Error thrown otherwise; an Error
/// thrown by `work` keeps its message.
std::string run_isolated(const std::string& file, const std::string& reader,
                         const std::function<std::string()>& work,
                         const IsolationLimits& limits = {});

std::string serialize(const std::vector<NurbsPatch>& patches,
                      const std::vector<std::string>& notes);
void deserialize_patches(const std::string& bytes, std::vector<NurbsPatch>& patches,
                         std::vector<std::string>& notes);

} // namespace mortise
