#include "geometry/io/isolated_reader.hpp"

#include "core/error.hpp"
#include "geometry/io/byte_stream.hpp"
#include "geometry/io/file_utilities.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <iostream>
#include <new>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define MORTISE_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MORTISE_ADDRESS_SANITIZER 1
#endif
#endif

namespace mortise {
namespace {

// Exit codes of the child (anything else, or a signal, is a crash).
constexpr int child_ok = 0, child_error = 3, child_out_of_memory = 4, child_exception = 5;

std::string read_all(const std::string& path) {
  std::string bytes;
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0)
    return bytes;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return bytes;
}

std::size_t default_memory_limit() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<std::size_t>(pages) * size / 2 : std::size_t(8) << 30;
}

std::string gibibytes(std::size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GiB", static_cast<double>(bytes) / (1 << 30));
  return text;
}

} // namespace

std::string run_isolated(const std::string& file, const std::string& reader,
                         const std::function<std::string()>& work, const IsolationLimits& limits) {
  std::string name = (std::filesystem::temp_directory_path() / "mortise-reader-XXXXXX").string();
  const int fd = ::mkstemp(name.data());
  MORTISE_CHECK(fd >= 0, file << ": cannot create a temporary file for the " << reader
                              << " reader (" << std::strerror(errno) << ")");
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const std::size_t bytes = limits.bytes > 0 ? limits.bytes : default_memory_limit();
  std::error_code error;
  const auto size = std::filesystem::file_size(file, error);
  const double megabytes = error ? 0.0 : static_cast<double>(size) / 1e6;
  const unsigned seconds = static_cast<unsigned>(
      std::ceil(limits.seconds > 0 ? std::max(1.0, limits.seconds) : 10.0 + 10.0 * megabytes));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fd);
    ::unlink(name.c_str());
    throw Error(file + ": cannot start the " + reader + " reader (" + std::strerror(errno) + ")");
  }
  if (child == 0) {
    // The child: limits, the work, its result into the file; never returns.
    std::signal(SIGINT, SIG_IGN); // the parent decides what an interrupt means
    // a crash ends the child with its signal (no sanitizer's or debugger's handler in between)
    for (const int s : {SIGALRM, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
      std::signal(s, SIG_DFL);
#ifndef MORTISE_ADDRESS_SANITIZER
    const rlimit memory{bytes, bytes};
    ::setrlimit(RLIMIT_AS, &memory);
#endif
    const rlimit cpu{seconds, seconds + 1};
    ::setrlimit(RLIMIT_CPU, &cpu);
    ::alarm(seconds);
    int code = child_ok;
    std::string result;
    try {
      result = work();
    } catch (const Error& e) {
      code = child_error;
      result = e.what();
    } catch (const std::bad_alloc&) {
      code = child_out_of_memory;
    } catch (const std::exception& e) {
      code = child_exception;
      result = e.what();
    } catch (...) {
      code = child_exception;
      result = "an exception of unknown type";
    }
    const bool written = write_all(fd, result);
    ::close(fd);
    std::fflush(nullptr);
    ::_exit(written ? code : child_exception);
  }
  ::close(fd);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string result = read_all(name);
  ::unlink(name.c_str());
  if (WIFEXITED(status)) {
    switch (WEXITSTATUS(status)) {
    case child_ok:
      return result;
    case child_error:
      throw Error(result);
    case child_out_of_memory:
      throw Error(file + ": " + reader + " needs more than " + gibibytes(bytes) +
                  " of memory for this file; stopped (is the file damaged?)");
    case child_exception:
      throw Error(file + ": " + reader + " failed on the file: " +
                  (result.empty() ? std::string("(no message)") : result));
    default:
      throw Error(file + ": " + reader + " stopped with exit status " +
                  std::to_string(WEXITSTATUS(status)) + " reading the file");
    }
  }
  const int signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  if (signal == SIGALRM || signal == SIGXCPU || signal == SIGKILL)
    throw Error(file + ": " + reader + " took longer than " + std::to_string(seconds) +
                " s reading the file; stopped (is the file damaged?)");
  throw Error(file + ": " + reader + " crashed reading the file (" +
              (signal ? std::string(strsignal(signal)) : std::string("unknown status")) +
              "); the file is probably damaged");
}

std::string serialize(const std::vector<NurbsPatch>& patches,
                      const std::vector<std::string>& notes) {
  ByteWriter w;
  w.integer(static_cast<long long>(patches.size()));
  for (const NurbsPatch& p : patches) {
    w.integer(p.parametric_dimension());
    for (int d = 0; d < p.parametric_dimension(); ++d) {
      const KnotVector& kv = p.knot_vector(d);
      w.integer(kv.degree());
      w.integer(kv.size());
      for (const double u : kv.knots())
        w.real(u);
    }
    w.integer(p.n_control_points());
    for (int a = 0; a < p.n_control_points(); ++a) {
      for (int c = 0; c < 3; ++c)
        w.real(p.control_points()(a, c));
      w.real(p.weights()[a]);
    }
  }
  w.integer(static_cast<long long>(notes.size()));
  for (const std::string& note : notes)
    w.text(note);
  return w.take();
}

void deserialize_patches(const std::string& bytes, std::vector<NurbsPatch>& patches,
                         std::vector<std::string>& notes) {
  ByteReader r(bytes);
  const std::size_t n = r.count(sizeof(long long));
  for (std::size_t k = 0; k < n; ++k) {
    const long long dim = r.integer();
    MORTISE_CHECK(dim >= 1 && dim <= 3, "a reader's result is damaged (dimension " << dim << ")");
    std::vector<KnotVector> knots;
    for (long long d = 0; d < dim; ++d) {
      const int degree = static_cast<int>(r.integer());
      std::vector<double> values(r.count(sizeof(double)));
      for (double& u : values)
        u = r.real();
      knots.emplace_back(degree, std::move(values));
    }
    const std::size_t m = r.count(4 * sizeof(double));
    ControlNet points(static_cast<Eigen::Index>(m), 3);
    Eigen::VectorXd weights(static_cast<Eigen::Index>(m));
    for (std::size_t a = 0; a < m; ++a) {
      for (int c = 0; c < 3; ++c)
        points(static_cast<Eigen::Index>(a), c) = r.real();
      weights[static_cast<Eigen::Index>(a)] = r.real();
    }
    patches.emplace_back(std::move(knots), std::move(points), std::move(weights));
  }
  notes.resize(r.count(sizeof(long long)));
  for (std::string& note : notes)
    note = r.text();
}

} // namespace mortise
