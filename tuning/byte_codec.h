// Bytes for results that cross process boundaries (tuning/parallel_map.h sends each run's result
// from the MPI rank that computed it to every other rank). Native byte order and sizes: every rank
// of one run is the same build on the same kind of machine, so this is no file format.
//
// A struct is encoded by one field list used both ways, so the two directions cannot drift apart:
//
//   template <class Io, class R, IfType<Run, R> = 0>  // R is Run or const Run
//   void Fields(Io& io, R& r) { io(r.a); io(r.b); io(r.trace); }
//   std::string bytes = Encode(run);   Decode(bytes, &run);
//
// Arithmetic values, enums and trivially copyable structs (Metrics, TraceRow) are copied as bytes;
// strings and vectors carry their length; anything else needs a Fields overload found by ADL
// (a struct passes through io(x) when `Fields(io, x)` is declared for it).
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace yawlab {

// For Fields overloads: enabled when U is T or const T.
template <class T, class U>
using IfType = std::enable_if_t<std::is_same_v<std::remove_const_t<U>, T>, int>;

class ByteWriter {
 public:
  template <class T>
  void operator()(const T& value) {
    if constexpr (std::is_trivially_copyable_v<T>) {
      const char* p = reinterpret_cast<const char*>(&value);
      bytes_.append(p, sizeof(T));
    } else {
      Fields(*this, value);
    }
  }
  void operator()(const std::string& s) {
    (*this)(static_cast<std::uint64_t>(s.size()));
    bytes_ += s;
  }
  template <class T>
  void operator()(const std::vector<T>& v) {
    (*this)(static_cast<std::uint64_t>(v.size()));
    if constexpr (std::is_trivially_copyable_v<T>) {
      if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    } else {
      for (const T& x : v) (*this)(x);
    }
  }
  const std::string& bytes() const { return bytes_; }
  std::string Take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  void operator()(T& value) {
    if constexpr (std::is_trivially_copyable_v<T>) {
      std::memcpy(reinterpret_cast<char*>(&value), Take(sizeof(T)), sizeof(T));
    } else {
      Fields(*this, value);
    }
  }
  void operator()(std::string& s) {
    const std::uint64_t n = Size();
    s.assign(Take(n), n);
  }
  template <class T>
  void operator()(std::vector<T>& v) {
    const std::uint64_t n = Size();
    v.resize(n);
    if constexpr (std::is_trivially_copyable_v<T>) {
      if (n > 0) std::memcpy(reinterpret_cast<char*>(v.data()), Take(n * sizeof(T)), n * sizeof(T));
    } else {
      for (T& x : v) (*this)(x);
    }
  }
  bool done() const { return pos_ == bytes_.size(); }

 private:
  std::uint64_t Size() {
    std::uint64_t n = 0;
    (*this)(n);
    return n;
  }
  const char* Take(std::uint64_t n) {
    if (n > bytes_.size() - pos_) throw std::runtime_error("ByteReader: truncated result bytes");
    const char* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }
  const std::string& bytes_;
  size_t pos_ = 0;
};

// The bytes of `value` (which has a Fields overload or is trivially copyable), and back.
template <class T>
std::string Encode(const T& value) {
  ByteWriter w;
  w(value);
  return w.Take();
}
template <class T>
void Decode(const std::string& bytes, T* value) {
  ByteReader r(bytes);
  r(*value);
  if (!r.done()) throw std::runtime_error("ByteReader: result bytes left over");
}

}  // namespace yawlab
