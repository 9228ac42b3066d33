#pragma once
// Plain values as bytes, for results that cross a process boundary (isolated_reader.hpp): the
// same binary writes and reads them, so values go as their in-memory bytes. The reader checks
// every length against what is left, so damaged bytes are an Error, never a read past the end.

#include "core/error.hpp"

#include <cstddef>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace mortise {

class ByteWriter {
public:
  void integer(long long v) { raw(&v, sizeof v); }
  void real(double v) { raw(&v, sizeof v); }
  void text(const std::string& s) {
    integer(static_cast<long long>(s.size()));
    bytes_ += s;
  }
  template <class T> void values(const std::vector<T>& v) {
    integer(static_cast<long long>(v.size()));
    raw(v.data(), v.size() * sizeof(T));
  }
  std::string take() { return std::move(bytes_); }

private:
  void raw(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class ByteReader {
public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  long long integer() {
    long long v = 0;
    raw(&v, sizeof v);
    return v;
  }
  double real() {
    double v = 0;
    raw(&v, sizeof v);
    return v;
  }
  /// A count that the remaining bytes can hold at `each` bytes per item.
  std::size_t count(std::size_t each) {
    const long long n = integer();
    MORTISE_CHECK(n >= 0 && static_cast<std::size_t>(n) <= (bytes_.size() - at_) / each,
                  "a reader's result is damaged (a count of " << n << ")");
    return static_cast<std::size_t>(n);
  }
  std::string text() {
    const std::size_t n = count(1);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  template <class T> std::vector<T> values() {
    std::vector<T> v(count(sizeof(T)));
    raw(v.data(), v.size() * sizeof(T));
    return v;
  }
  bool at_end() const { return at_ == bytes_.size(); }

private:
  void raw(void* p, std::size_t n) {
    MORTISE_CHECK(n <= bytes_.size() - at_, "a reader's result is damaged (too short)");
    if (n > 0)
      std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

} // namespace mortise
