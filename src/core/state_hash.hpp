#pragma once
#include <cstdint>
#include <cstring>
#include <string>

namespace micpdem {

// 64-bit FNV-1a over raw bytes. Written here because no Debian package offers a small, stable,
// platform-independent byte hash (std::hash is neither specified nor stable across libraries),
// and the state hash in summary.json must mean the same on every machine.
class StateHash {
 public:
  void add_bytes(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      value_ ^= bytes[i];
      value_ *= 0x100000001b3ULL;
    }
  }
  void add_double(double x) {
    // +0 and -0 compare equal but differ in bits; hash what is stored, since the goal is
    // bit-identity.
    add_bytes(&x, sizeof x);
  }
  std::uint64_t value() const { return value_; }
  std::string hex() const;

 private:
  std::uint64_t value_ = 0xcbf29ce484222325ULL;
};

}  // namespace micpdem
