#include "geometry/io/file_utilities.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <unistd.h>

namespace mortise {

void check_input_file(const std::string& path) {
  // (the error_code overloads: a name too long for the file system is an input error, not a
  // std::filesystem exception; found by fuzz_scene)
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  MORTISE_CHECK(!error || error == std::errc::no_such_file_or_directory,
                path << ": cannot be read (" << error.message() << ")");
  MORTISE_CHECK(std::filesystem::exists(status), path << ": no such file");
  MORTISE_CHECK(!std::filesystem::is_directory(status),
                path << ": is a directory, expected a file");
  // A regular file (not a device such as /dev/zero, read without end).
  MORTISE_CHECK(std::filesystem::is_regular_file(status),
                path << ": is not a regular file (a device, a pipe or a socket)");
}

std::string read_text_file(const std::string& path) {
  check_input_file(path);
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  MORTISE_CHECK(!error, path << ": cannot be read (" << error.message() << ")");
  MORTISE_CHECK(size <= max_text_file_bytes, path << ": " << size << " bytes, more than the "
                                                  << max_text_file_bytes
                                                  << " a geometry or scene file may have");
  std::ifstream in(path, std::ios::binary);
  MORTISE_CHECK(in, path << ": cannot be opened for reading");
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  MORTISE_CHECK(in.gcount() == static_cast<std::streamsize>(size), path << ": cannot be read");
  return text;
}

void move_into_place(const std::string& temporary, const std::string& path) {
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::remove(temporary.c_str());
    throw Error(path + ": cannot be written (" + error.message() + ")");
  }
}

std::string temporary_beside(const std::string& path, const std::string& extension) {
  return path + ".tmp-" + std::to_string(::getpid()) + extension;
}

void check_written(const std::string& temporary, const std::string& path,
                   std::optional<std::uintmax_t> size, const std::string& tail) {
  // On disk before it is renamed into place (fsync), as long as was written, and ending as the
  // format ends: a full disk can truncate a file whose writer still reported success.
  const int fd = ::open(temporary.c_str(), O_RDONLY);
  bool complete = fd >= 0 && ::fsync(fd) == 0;
  std::error_code error;
  const std::uintmax_t written = std::filesystem::file_size(temporary, error);
  complete = complete && !error && (!size || written == *size) && written >= tail.size();
  if (complete && !tail.empty()) {
    std::string end(tail.size(), '\0');
    complete = ::pread(fd, end.data(), end.size(), static_cast<off_t>(written - tail.size())) ==
                   static_cast<ssize_t>(end.size()) &&
               end == tail;
  }
  if (fd >= 0)
    ::close(fd);
  if (!complete) {
    std::remove(temporary.c_str());
    throw Error(path + ": writing failed (the file is incomplete: is the disk full?); the "
                       "previous version, if any, is left in place");
  }
}

void write_text_file_atomically(const std::string& path, const std::string& content) {
  const std::string temporary = temporary_beside(path);
  {
    std::ofstream out(temporary, std::ios::binary);
    MORTISE_CHECK(out, path << ": cannot be opened for writing");
    out << content;
    out.close();
    if (!out) {
      std::remove(temporary.c_str());
      throw Error(path + ": writing failed");
    }
  }
  check_written(temporary, path, content.size(), "");
  move_into_place(temporary, path);
}

bool write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string sibling_path(const std::string& path, const std::string& ending) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + ending)).string();
}

std::string file_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::string line_and_column(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::size_t line = 1 + std::count(text.begin(), text.begin() + offset, '\n');
  const std::size_t last_newline = text.rfind('\n', offset == 0 ? 0 : offset - 1);
  const std::size_t column = last_newline == std::string::npos ? offset + 1 : offset - last_newline;
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

} // namespace mortise
