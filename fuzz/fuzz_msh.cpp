// The .msh path as every command takes it: gmsh reads the input in another process
// (read_msh_content), and this process runs what read_msh runs in mortise's own: the bytes
// back (deserialize_msh_content), the checks and the conversion (lagrange_mesh_from_msh) and
// what `info` computes of the mesh (mesh_statistics), with coverage guiding the fuzzer.
//
// gmsh's process is a worker that stays up between inputs, where read_msh forks one child per
// file: a fork of this sanitized process costs about 20 ms, so 10^6 inputs would take 7 hours.
// The worker is started again after it dies, hangs (10 s, read_msh's limit for a small file) or
// has read 1000 inputs. Whatever ends the worker is what read_msh reports as an Error, not a
// finding: a crash of gmsh, and a sanitizer's report there too (the build's AddressSanitizer
// sees gmsh's heap: gmsh 4.8 frees memory it did not allocate on some damaged files), so the
// worker's messages go to /dev/null. (A single allocation in the worker past -malloc_limit_mb
// still makes libFuzzer's inherited malloc hook write an oom- file before the worker ends; only
// the campaign's exit status says whether the fuzzer's own process failed.) The only mortise code
// in the worker is read_msh_content's calls of gmsh's API and the serialization; everything that
// checks gmsh's data runs here.
#include "fuzz/fuzz_common.hpp"
#include "geometry/io/gmsh_mesh.hpp"

#include <sanitizer/common_interface_defs.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <optional>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using namespace mortise;

constexpr int inputs_per_worker = 1000;
constexpr int seconds_per_input = 10;

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

/// Reads `size` bytes until `deadline`; `hung` says that the deadline passed.
bool read_all(int fd, void* data, std::size_t size, std::chrono::steady_clock::time_point deadline,
              bool& hung) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    pollfd ready{fd, POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    const int r = ::poll(&ready, 1, static_cast<int>(std::max<long>(0, left.count())));
    if (r < 0 && errno == EINTR)
      continue;
    if (r <= 0) {
      hung = r == 0;
      return false;
    }
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

void worker_died() {
  ::_exit(1);
}

[[noreturn]] void serve(const std::string& path, int requests, int replies) {
  // The worker inherits libFuzzer's handlers: without this a sanitizer's report there would
  // make it write the input as a crash file, as if the fuzzer's own process had failed.
  __sanitizer_set_death_callback(worker_died);
  std::signal(SIGINT, SIG_IGN);
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::close(null);
  }
  for (const int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) // gmsh's crashes as signals
    std::signal(s, SIG_DFL);
  char go = 0;
  while (::read(requests, &go, 1) == 1) {
    char ok = 1;
    std::string bytes;
    try {
      bytes = serialize(read_msh_content(path));
    } catch (...) { // read_msh reports any exception of the reader as an Error
      ok = 0;
    }
    const std::size_t size = bytes.size();
    if (!write_all(replies, &ok, 1) || !write_all(replies, &size, sizeof size) ||
        !write_all(replies, bytes.data(), size))
      break;
  }
  ::_exit(0);
}

class GmshWorker {
public:
  explicit GmshWorker(std::string path) : path_(std::move(path)) {}
  ~GmshWorker() { stop(); }

  /// What gmsh read of the file at path(), or nothing where the read failed.
  std::optional<std::string> read() {
    if (pid_ <= 0 || served_ == inputs_per_worker)
      start();
    ++served_;
    const char go = 1;
    char ok = 0;
    std::size_t size = 0;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::seconds(seconds_per_input);
    bool hung = false;
    std::string bytes;
    if (write_all(requests_, &go, 1) && read_all(replies_, &ok, 1, deadline, hung) &&
        read_all(replies_, &size, sizeof size, deadline, hung)) {
      bytes.resize(size);
      if (read_all(replies_, bytes.data(), size, deadline, hung))
        return ok ? std::optional<std::string>(std::move(bytes)) : std::nullopt;
    }
    stop(hung); // crashed or hung: read_msh's Error
    return std::nullopt;
  }

  const std::string& path() const { return path_; }

private:
  void start() {
    stop();
    int to_worker[2], from_worker[2];
    if (::pipe(to_worker) != 0 || ::pipe(from_worker) != 0)
      std::abort();
    std::fflush(nullptr);
    pid_ = ::fork();
    if (pid_ < 0)
      std::abort();
    if (pid_ == 0) {
      ::close(to_worker[1]);
      ::close(from_worker[0]);
      serve(path_, to_worker[0], from_worker[1]);
    }
    ::close(to_worker[0]);
    ::close(from_worker[1]);
    requests_ = to_worker[1];
    replies_ = from_worker[0];
    served_ = 0;
  }

  /// Ends the worker: killed if it hangs, else it ends itself (at the end of its requests).
  void stop(bool hung = false) {
    if (pid_ <= 0)
      return;
    ::close(requests_);
    ::close(replies_);
    if (hung)
      ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }

  std::string path_;
  pid_t pid_ = -1;
  int requests_ = -1, replies_ = -1, served_ = 0;
};

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static GmshWorker worker([] {
    std::string name =
        (std::filesystem::temp_directory_path() / "mortise-fuzz-XXXXXX.msh").string();
    const int fd = ::mkstemps(name.data(), 4);
    if (fd >= 0)
      ::close(fd);
    return name;
  }());
  if (std::FILE* f = std::fopen(worker.path().c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  const std::optional<std::string> bytes = worker.read();
  if (!bytes)
    return 0;
  try {
    const LagrangeMesh mesh =
        lagrange_mesh_from_msh(deserialize_msh_content(*bytes), worker.path());
    (void)mesh_statistics(mesh);
  } catch (const Error&) {
  }
  return 0;
}
