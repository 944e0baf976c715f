#pragma once
// Plain binary state, written and read back field by field (checkpoints, io/checkpoint.hpp):
// trivially copyable values in the machine's byte order, vectors and strings prefixed by their
// length. A reader never reads past its end: a short or damaged stream is a StreamError.

#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace mixsph {

class StreamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    putBytes(&v, sizeof v);
  }
  template <class T>
  void putSpan(std::span<const T> v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    putBytes(v.data(), v.size_bytes());
  }
  template <class T>
  void putVector(const std::vector<T>& v) {
    putSpan(std::span<const T>(v));
  }
  void putString(const std::string& s) { putSpan(std::span<const char>(s.data(), s.size())); }
  void putBytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::byte*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
  }
  void reserve(std::size_t n) { bytes_.reserve(n); }
  const std::vector<std::byte>& bytes() const { return bytes_; }
  std::vector<std::byte>& bytes() { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    getBytes(&v, sizeof v);
    return v;
  }
  // A length, checked against what is left (each element at least `elementBytes`).
  std::size_t getLength(std::size_t elementBytes) {
    const auto n = get<std::uint64_t>();
    if (elementBytes > 0 && n > remaining() / elementBytes) throw StreamError("a length runs past the end");
    return std::size_t(n);
  }
  template <class T>
  std::vector<T> getVector() {
    std::vector<T> v(getLength(sizeof(T)));
    getBytes(v.data(), v.size() * sizeof(T));
    return v;
  }
  // Exactly `out.size()` values, or a StreamError naming `what`.
  template <class T>
  void getInto(std::span<T> out, const char* what) {
    if (getLength(sizeof(T)) != out.size()) throw StreamError(std::string(what) + ": the size differs");
    getBytes(out.data(), out.size_bytes());
  }
  std::string getString() {
    std::string s(getLength(1), '\0');
    getBytes(s.data(), s.size());
    return s;
  }
  void getBytes(void* p, std::size_t n) {
    if (n > remaining()) throw StreamError("the data ends early");
    if (n > 0) std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  std::size_t remaining() const { return bytes_.size() - at_; }

 private:
  std::span<const std::byte> bytes_;
  std::size_t at_ = 0;
};

}  // namespace mixsph
