// Bytes for what processes exchange (distribution.hpp): values travel as their bits (memcpy),
// so what is gathered is what was computed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace pneumo::validate::detail {

template <typename T>
void Put(std::string* out, T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out->append(bytes, sizeof(T));
}

inline void PutText(std::string* out, const std::string& text) {
  Put<std::uint64_t>(out, text.size());
  out->append(text);
}

// Reads what Put wrote, in order; throws std::runtime_error past the end.
class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    if (bytes_.size() - at_ < sizeof(T)) throw std::runtime_error("a distributed run's share is truncated");
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::size_t Count() { return static_cast<std::size_t>(Get<std::uint64_t>()); }
  std::string Text(std::size_t n) {
    if (bytes_.size() - at_ < n) throw std::runtime_error("a distributed run's share is truncated");
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::string Text() { return Text(Count()); }

 private:
  const std::string& bytes_;
  std::size_t at_{0};
};

}  // namespace pneumo::validate::detail
