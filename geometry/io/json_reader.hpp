#pragma once
// Validating access to JSON input (nlohmann-json) for the file readers: every error names the file
// and the JSON path of the entry, e.g. "scene.json: bodies[0].material.E: expected a number".

#include "core/error.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

namespace mortise::json {

using Json = nlohmann::json;

/// Where in the file an entry is.
struct Context {
  std::string source;
  std::string path;
  Context operator[](const std::string& key) const {
    return {source, path.empty() ? key : path + "." + key};
  }
  Context operator[](std::size_t index) const {
    return {source, path + "[" + std::to_string(index) + "]"};
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(source + ": " + (path.empty() ? std::string("top level") : path) + ": " + what);
  }
};

/// Parses text; a syntax error names the file, line and column.
Json parse(const std::string& text, const std::string& source);

/// j must be an object with all `required` keys and no key outside required and optional.
void expect_keys(const Json& j, const Context& at, const std::set<std::string>& required,
                 const std::set<std::string>& optional);

const Json& array_at(const Json& j, const Context& at);
double number_at(const Json& j, const Context& at);
double positive_number_at(const Json& j, const Context& at);
int integer_at(const Json& j, const Context& at);
bool boolean_at(const Json& j, const Context& at);
std::string string_at(const Json& j, const Context& at);
/// An array of n numbers.
std::vector<double> numbers_at(const Json& j, const Context& at, std::size_t n);
/// An array of 3 numbers as a vector.
Eigen::Vector3d vector3_at(const Json& j, const Context& at);
/// An array of 3 numbers, not all zero, as a unit vector.
Eigen::Vector3d unit_vector3_at(const Json& j, const Context& at);
/// An array of strings.
std::vector<std::string> strings_at(const Json& j, const Context& at);
/// A name that becomes part of file names and of CSV and XML files (a body, a contact pair, a
/// reaction): 1 to 64 letters, digits, '-', '_' and '.', not starting with '.'.
std::string name_at(const Json& j, const Context& at);

/// The JSON library's name and version (for --version).
std::string library_version();

} // namespace mortise::json
