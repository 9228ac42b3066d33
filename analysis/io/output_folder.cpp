#include "analysis/io/output_folder.hpp"

#include "core/error.hpp"
#include "geometry/io/file_utilities.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sstream>
#include <sys/file.h>
#include <unistd.h>
#include <vector>

namespace mortise {
namespace {

namespace fs = std::filesystem;

constexpr const char* lock_name = ".mortise.lock";
constexpr const char* reserve_name = ".mortise.reserve";
constexpr off_t reserve_bytes = off_t{1} << 18;

/// A plain file name of the folder (no path, not . or ..).
bool is_plain_name(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
}

/// The names mortise writes into an output folder: only those may a manifest have removed.
bool is_output_name(const std::string& name) {
  static const char* const endings[] = {".vtu",  ".pvd",  ".csv", ".svg",
                                        ".json", ".html", ".log", ".py"};
  if (!is_plain_name(name) || name.starts_with(".mortise"))
    return false;
  if (name == "manifest.txt")
    return true;
  return std::any_of(std::begin(endings), std::end(endings),
                     [&](const char* ending) { return name.ends_with(ending); });
}

/// The text of the lock file (the holder's pid and command), or "" if unreadable.
std::string lock_holder(int fd) {
  char text[512] = {};
  const ssize_t n = ::pread(fd, text, sizeof(text) - 1, 0);
  std::string holder(text, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0'))
    holder.pop_back();
  return holder;
}

} // namespace

bool is_temporary_name(const std::string& name) {
  const std::size_t at = name.rfind(".tmp-");
  if (at == std::string::npos || at == 0)
    return false;
  std::size_t k = at + 5, digits = 0;
  while (k < name.size() && std::isdigit(static_cast<unsigned char>(name[k])))
    ++k, ++digits;
  if (digits == 0)
    return false;
  if (k == name.size())
    return true;
  // an extension after the pid: ".vtu", ".msh", ...
  if (name[k] != '.' || k + 1 == name.size())
    return false;
  return std::all_of(name.begin() + static_cast<long>(k) + 1, name.end(),
                     [](unsigned char c) { return std::isalnum(c); });
}

OutputFolder::OutputFolder(std::string directory, const std::string& command, bool wait)
    : directory_(std::move(directory)) {
  std::error_code error;
  fs::create_directories(directory_, error);
  MORTISE_CHECK(!error && fs::is_directory(directory_, error),
                directory_ << ": cannot create the output directory (" << error.message() << ")");
  lock_ = ::open(path(lock_name).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  MORTISE_CHECK(lock_ >= 0, directory_ << ": cannot create the folder's lock " << lock_name << " ("
                                       << std::strerror(errno) << ")");
  int locked = ::flock(lock_, LOCK_EX | LOCK_NB);
  if (locked != 0 && errno == EWOULDBLOCK && wait)
    while ((locked = ::flock(lock_, LOCK_EX)) != 0 && errno == EINTR) {
    }
  if (locked != 0) {
    const std::string holder = lock_holder(lock_);
    ::close(lock_);
    throw Error(directory_ + ": another run of mortise (" +
                (holder.empty() ? std::string("its pid unknown") : "pid " + holder) +
                ") is writing into this folder; wait for it (--wait) or choose another output "
                "folder (-o)");
  }
  try {
    MORTISE_CHECK(::ftruncate(lock_, 0) == 0 &&
                      write_all(lock_, std::to_string(::getpid()) + ": " + command + "\n"),
                  path(lock_name) << ": cannot be written (" << std::strerror(errno) << ")");
    // What is there: mortise's manifest, the temporaries a killed run left, anything else.
    const std::string manifest = path("manifest.txt");
    bool ours = false;
    if (fs::is_regular_file(manifest, error)) {
      std::istringstream listed(read_text_file(manifest));
      std::string line;
      ours = std::getline(listed, line) && line == manifest_signature;
      while (ours && std::getline(listed, line))
        if (is_plain_name(line) && line != "manifest.txt")
          previous_.insert(line);
    }
    std::vector<std::string> foreign, temporaries;
    for (const fs::directory_entry& entry : fs::directory_iterator(directory_, error)) {
      const std::string name = entry.path().filename().string();
      if (name == lock_name || name == reserve_name)
        continue;
      (is_temporary_name(name) ? temporaries : foreign).push_back(name);
    }
    if (!ours && !(foreign.empty() && temporaries.empty())) {
      foreign.insert(foreign.end(), temporaries.begin(), temporaries.end());
      std::sort(foreign.begin(), foreign.end());
      std::string names;
      for (std::size_t k = 0; k < foreign.size() && k < 5; ++k)
        names += (k ? ", " : "") + foreign[k];
      if (foreign.size() > 5)
        names += " and " + std::to_string(foreign.size() - 5) + " more";
      throw Error(directory_ + ": the folder holds files that mortise did not write (" + names +
                  ") and no manifest of mortise's" +
                  (fs::exists(manifest, error) ? " (its manifest.txt is not mortise's)" : "") +
                  "; choose a new or empty output folder (-o), "
                  "or one that an earlier run of mortise wrote");
    }
    for (const std::string& name : temporaries)
      fs::remove(path(name), error);
    if (!ours) // a new folder: the manifest before any file
      append_to_manifest("");
  } catch (...) {
    ::close(lock_);
    throw;
  }
  // The reserve, if the disk has room for it.
  const int reserve = ::open(path(reserve_name).c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (reserve >= 0) {
    const bool made = ::posix_fallocate(reserve, 0, reserve_bytes) == 0;
    ::close(reserve);
    if (!made)
      ::unlink(path(reserve_name).c_str());
  }
}

OutputFolder::~OutputFolder() {
  free_reserve();
  ::close(lock_); // (the lock file stays: removing it would let two runs lock two files)
}

void OutputFolder::append_to_manifest(const std::string& name) {
  const std::string manifest = path("manifest.txt");
  const int fd = ::open(manifest.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  const bool start = fd >= 0 && ::lseek(fd, 0, SEEK_END) == 0;
  const std::string text = (start ? std::string(manifest_signature) + "\n" : std::string()) +
                           (name.empty() ? "" : name + "\n");
  const bool written = fd >= 0 && write_all(fd, text);
  const int failure = errno;
  if (fd >= 0)
    ::close(fd);
  MORTISE_CHECK(written, manifest << ": cannot be written (" << std::strerror(failure) << ")");
}

void OutputFolder::claim(const std::string& name) {
  MORTISE_ASSERT(is_plain_name(name));
  if (!claimed_.insert(name).second)
    return;
  if (previous_.erase(name) == 0) // (a name of the previous run is listed already)
    append_to_manifest(name);
}

void OutputFolder::release_previous() {
  if (previous_.empty())
    return;
  std::error_code error;
  for (const std::string& name : previous_)
    if (is_output_name(name))
      fs::remove(path(name), error);
  previous_.clear();
  write_manifest();
}

void OutputFolder::write_manifest() {
  std::string text = std::string(manifest_signature) + "\n";
  std::set<std::string> names = claimed_;
  names.insert(previous_.begin(), previous_.end());
  names.insert("manifest.txt");
  for (const std::string& name : names)
    text += name + "\n";
  write_text_file_atomically(path("manifest.txt"), text);
}

bool OutputFolder::free_reserve() {
  return ::unlink(path(reserve_name).c_str()) == 0;
}

} // namespace mortise
