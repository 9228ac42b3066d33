#pragma once
// Small helpers shared by the file adapters.

#include <cstdint>
#include <optional>
#include <string>

namespace mortise {

/// The whole file as a string; throws mortise::Error naming the file if it cannot be read.
std::string read_text_file(const std::string& path);
/// Throws an Error naming the file unless `path` is an existing regular file (never a
/// std::filesystem exception: a name too long, a loop of links and the like are input errors).
void check_input_file(const std::string& path);
/// The largest text file read_text_file accepts (1 GiB).
constexpr std::uintmax_t max_text_file_bytes = std::uintmax_t{1} << 30;

/// Checks a temporary file written for `path` before it is renamed into place: fsync, its size
/// (if given) and its last bytes (`tail`, if not empty). Throws mortise::Error naming `path`,
/// and removes the temporary, if it is incomplete.
void check_written(const std::string& temporary, const std::string& path,
                   std::optional<std::uintmax_t> size, const std::string& tail);

/// Writes `content` to a temporary file beside `path` and renames it into place, so that a failed
/// write never leaves a half-written output. Throws mortise::Error naming the file.
void write_text_file_atomically(const std::string& path, const std::string& content);

/// Writes all of `bytes` to the file descriptor `fd` (again after EINTR and short writes);
/// false if it could not (errno says why).
bool write_all(int fd, const std::string& bytes);

/// Renames a finished temporary file to `path` (removing the temporary if that fails); throws
/// mortise::Error naming `path`. The last step of every atomic write.
void move_into_place(const std::string& temporary, const std::string& path);

/// A temporary file name beside `path`, unique to this process, ending in `extension`.
std::string temporary_beside(const std::string& path, const std::string& extension = "");

/// The file beside `path` with the same stem and another ending: ("out/a.vtu", ".net.vtu") ->
/// "out/a.net.vtu".
std::string sibling_path(const std::string& path, const std::string& ending);

/// The lower-case extension with its dot (".json"), or "" if none.
std::string file_extension(const std::string& path);

/// "line L, column C" of byte offset `offset` in `text`.
std::string line_and_column(const std::string& text, std::size_t offset);

} // namespace mortise
