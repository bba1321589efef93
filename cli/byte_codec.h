#pragma once
/// A compact binary encoding for the messages MPI ranks send each other:
/// doubles as their 8 bytes (exact, NaN and infinities included, which a
/// decimal text format would have to special-case), integers as 8 bytes,
/// strings and sequences with a length prefix. All ranks run the same
/// executable on the same kind of machine, so the byte order is the native one.
#include <complex>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace dribble {

class ByteWriter {
 public:
  void Double(double v) { Raw(&v, sizeof v); }
  void Int(std::int64_t v) { Raw(&v, sizeof v); }
  void Bool(bool v) { Int(v ? 1 : 0); }
  void String(const std::string& s) {
    Int(static_cast<std::int64_t>(s.size()));
    bytes_.append(s);
  }
  void Complex(std::complex<double> c) {
    Double(c.real());
    Double(c.imag());
  }
  template <typename Sequence>
  void Doubles(const Sequence& values) {
    Int(static_cast<std::int64_t>(values.size()));
    for (const double v : values) Double(v);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void Raw(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

/// Reads what ByteWriter wrote, in the same order; throws std::runtime_error
/// on a truncated message.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  double Double() { return Raw<double>(); }
  std::int64_t Int() { return Raw<std::int64_t>(); }
  bool Bool() { return Int() != 0; }
  std::string String() {
    const std::size_t n = Length();
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::complex<double> Complex() {
    const double re = Double();
    return {re, Double()};
  }
  std::vector<double> Doubles() {
    const std::size_t n = Length(sizeof(double));
    std::vector<double> values(n);
    for (double& v : values) v = Double();
    return values;
  }
  bool done() const { return pos_ == bytes_.size(); }

 private:
  template <typename T>
  T Raw() {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T));
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  // A length prefix, checked against the bytes left so that a corrupt
  // message cannot ask for a huge allocation.
  std::size_t Length(std::size_t element_size = 1) {
    const std::int64_t n = Int();
    if (n < 0) throw std::runtime_error("corrupt message between ranks (negative length)");
    if (static_cast<std::size_t>(n) > (bytes_.size() - pos_) / element_size) {
      throw std::runtime_error("truncated message between ranks");
    }
    return static_cast<std::size_t>(n);
  }
  void Need(std::size_t n) const {
    if (bytes_.size() - pos_ < n) throw std::runtime_error("truncated message between ranks");
  }
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

}  // namespace dribble
