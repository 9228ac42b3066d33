#include "geometry/io/json_reader.hpp"

#include "geometry/io/file_utilities.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <limits>

namespace mortise::json {

Json parse(const std::string& text, const std::string& source) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw Error(source + ": malformed JSON at " +
                line_and_column(text, e.byte == 0 ? 0 : e.byte - 1) + ": " + e.what());
  } catch (const Json::out_of_range& e) { // a number beyond the range of a double: 1e309
    // nlohmann says "number overflow parsing '1e309'": find it, and the key before it
    const std::string what = e.what(), mark = "parsing '";
    const std::size_t from = what.find(mark), to = what.rfind('\'');
    const std::string number = from != std::string::npos && to > from
                                   ? what.substr(from + mark.size(), to - from - mark.size())
                                   : std::string();
    const std::size_t at = number.empty() ? std::string::npos : text.find(number);
    if (at == std::string::npos)
      throw Error(source + ": a number beyond the range of a double (" + what + ")");
    std::string key;
    const std::size_t colon = text.rfind(':', at);
    if (colon != std::string::npos) {
      const std::size_t close = text.rfind('"', colon),
                        open = close == std::string::npos || close == 0
                                   ? std::string::npos
                                   : text.rfind('"', close - 1);
      if (open != std::string::npos)
        key = " (key \"" + text.substr(open + 1, close - open - 1) + "\")";
    }
    throw Error(source + ": the number " + number + " at " + line_and_column(text, at) + key +
                " is beyond the range of a double");
  } catch (const Json::exception& e) {
    throw Error(source + ": " + e.what());
  }
}

void expect_keys(const Json& j, const Context& at, const std::set<std::string>& required,
                 const std::set<std::string>& optional) {
  if (!j.is_object())
    at.fail(std::string("expected an object, got ") + j.type_name());
  for (const auto& [key, value] : j.items()) {
    if (!required.count(key) && !optional.count(key)) {
      std::string known;
      for (const std::set<std::string>* keys : {&required, &optional})
        for (const std::string& k : *keys)
          known += (known.empty() ? "" : ", ") + k;
      at.fail("unknown key \"" + key + "\"; expected one of " + known);
    }
  }
  for (const std::string& key : required)
    if (!j.contains(key))
      at.fail("missing key \"" + key + "\"");
}

const Json& array_at(const Json& j, const Context& at) {
  if (!j.is_array())
    at.fail(std::string("expected an array, got ") + j.type_name());
  return j;
}

double number_at(const Json& j, const Context& at) {
  if (!j.is_number())
    at.fail(std::string("expected a number, got ") + j.type_name());
  return j.get<double>();
}

double positive_number_at(const Json& j, const Context& at) {
  const double value = number_at(j, at);
  if (!(value > 0.0))
    at.fail("expected a positive number, got " + j.dump());
  return value;
}

int integer_at(const Json& j, const Context& at) {
  if (!j.is_number_integer())
    at.fail(std::string("expected an integer, got ") + j.type_name());
  // (nlohmann's get<int> would cut an integer beyond int to another value)
  const bool fits = j.is_number_unsigned()
                        ? j.get<std::uint64_t>() <= std::uint64_t(std::numeric_limits<int>::max())
                        : j.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                              j.get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits)
    at.fail("the integer " + j.dump() + " is beyond the range of an int");
  return j.get<int>();
}

bool boolean_at(const Json& j, const Context& at) {
  if (!j.is_boolean())
    at.fail(std::string("expected true or false, got ") + j.type_name());
  return j.get<bool>();
}

std::string string_at(const Json& j, const Context& at) {
  if (!j.is_string())
    at.fail(std::string("expected a string, got ") + j.type_name());
  return j.get<std::string>();
}

std::vector<double> numbers_at(const Json& j, const Context& at, std::size_t n) {
  const Json& a = array_at(j, at);
  if (a.size() != n)
    at.fail("expected " + std::to_string(n) + " numbers, got " + std::to_string(a.size()));
  std::vector<double> values;
  for (std::size_t i = 0; i < n; ++i)
    values.push_back(number_at(a[i], at[i]));
  return values;
}

std::vector<std::string> strings_at(const Json& j, const Context& at) {
  const Json& a = array_at(j, at);
  std::vector<std::string> values;
  for (std::size_t i = 0; i < a.size(); ++i)
    values.push_back(string_at(a[i], at[i]));
  return values;
}

Eigen::Vector3d vector3_at(const Json& j, const Context& at) {
  const std::vector<double> v = numbers_at(j, at, 3);
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d unit_vector3_at(const Json& j, const Context& at) {
  const Eigen::Vector3d v = vector3_at(j, at);
  if (v.norm() < 1e-300)
    at.fail("expected a non-zero vector");
  return v.normalized();
}

std::string name_at(const Json& j, const Context& at) {
  const std::string name = string_at(j, at);
  const bool safe =
      !name.empty() && name.size() <= 64 && name.front() != '.' &&
      std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
      });
  if (!safe)
    at.fail("expected a name of 1 to 64 letters, digits, '-', '_' and '.', not starting with "
            "'.' (it becomes part of file names), got \"" +
            name + "\"");
  return name;
}

std::string library_version() {
  return "nlohmann-json " + std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
         std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
         std::to_string(NLOHMANN_JSON_VERSION_PATCH);
}

} // namespace mortise::json
