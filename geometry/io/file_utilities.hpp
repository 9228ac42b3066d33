#pragma once
// Small helpers shared by the file adapters.

#include <string>

namespace mortise {

/// The whole file as a string; throws mortise::Error naming the file if it cannot be read.
std::string read_text_file(const std::string& path);

/// Writes `content` to a temporary file beside `path` and renames it into place, so that a failed
/// write never leaves a half-written output. Throws mortise::Error naming the file.
void write_text_file_atomically(const std::string& path, const std::string& content);

/// The lower-case extension with its dot (".json"), or "" if none.
std::string file_extension(const std::string& path);

/// "line L, column C" of byte offset `offset` in `text`.
std::string line_and_column(const std::string& text, std::size_t offset);

} // namespace mortise
