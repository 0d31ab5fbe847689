#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace micpdem {

// A truncated or inconsistent checkpoint payload.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Types copied as their bytes (no pointers, no owned memory): numbers, enums, fixed-size Eigen
// types and plain structs that opt in with MICPDEM_CHECKPOINT_BYTES. The checkpoint is read back by
// the same build of micpdem only (the header says which), so layout and endianness are fixed.
template <class T>
struct CheckpointBytes : std::bool_constant<std::is_arithmetic_v<T> || std::is_enum_v<T>> {};
template <class S, int R, int C, int O, int MR, int MC>
struct CheckpointBytes<Eigen::Matrix<S, R, C, O, MR, MC>> : std::bool_constant<(R > 0 && C > 0)> {};
template <class S, int O>
struct CheckpointBytes<Eigen::Quaternion<S, O>> : std::true_type {};
#define MICPDEM_CHECKPOINT_BYTES(T)                                                 \
  template <>                                                                       \
  struct CheckpointBytes<T> : std::true_type {                                      \
    static_assert(std::is_trivially_destructible_v<T>, #T " owns memory");          \
  }

// One list of fields serves both directions: a class names its mutable state once,
//   void T::checkpoint(StateArchive& a) { a(x_, y_, z_); }
// and the archive writes it (saving) or overwrites it (loading). Vectors, strings, pairs,
// optionals, sets and maps of such fields are handled here; other types provide either a member
// checkpoint(StateArchive&) or a free checkpoint_fields(StateArchive&, T&) found by lookup.
class StateArchive {
 public:
  static StateArchive writer() { return StateArchive(); }
  static StateArchive reader(std::string_view bytes) {
    StateArchive a;
    a.loading_ = true;
    a.input_ = bytes;
    return a;
  }
  bool loading() const { return loading_; }
  const std::string& bytes() const { return output_; }
  bool at_end() const { return position_ == input_.size(); }

  template <class... T>
  void operator()(T&... values) {
    (item(values), ...);
  }
  // Saving from a const object: the archive only reads it then.
  template <class T>
  void save(const T& value) {
    item(const_cast<T&>(value));
  }

 private:
  StateArchive() = default;

  void bytes_io(void* data, std::size_t size) {
    if (size == 0) return;
    if (!loading_) {
      output_.append(static_cast<const char*>(data), size);
      return;
    }
    if (size > input_.size() - position_) throw CheckpointError("the checkpoint is truncated");
    std::memcpy(data, input_.data() + position_, size);
    position_ += size;
  }
  std::size_t size_io(std::size_t n, std::size_t element_size) {
    std::uint64_t v = n;
    bytes_io(&v, sizeof v);
    // A size that cannot fit the rest of the file is corruption, not a huge allocation.
    if (loading_ && element_size > 0 && v > (input_.size() - position_) / element_size) {
      throw CheckpointError("the checkpoint is inconsistent (a list longer than the file)");
    }
    return static_cast<std::size_t>(v);
  }

  template <class T>
  static constexpr std::size_t min_size() {
    return CheckpointBytes<T>::value ? sizeof(T) : 1;
  }

  template <class T>
  void item(T& v) {
    if constexpr (CheckpointBytes<T>::value) {
      bytes_io(&v, sizeof(T));
    } else if constexpr (requires { v.checkpoint(*this); }) {
      v.checkpoint(*this);
    } else {
      checkpoint_fields(*this, v);
    }
  }
  void item(std::string& s) {
    const std::size_t n = size_io(s.size(), 1);
    if (loading_) s.resize(n);
    bytes_io(s.data(), n);
  }
  void item(bool& b) {
    std::uint8_t v = b ? 1 : 0;
    bytes_io(&v, 1);
    if (loading_ && v > 1) throw CheckpointError("the checkpoint is inconsistent (a flag)");
    b = v != 0;
  }
  template <class T, class A>
  void item(std::vector<T, A>& v) {
    const std::size_t n = size_io(v.size(), min_size<T>());
    if (loading_) {
      v.clear();
      v.resize(n);
    }
    if constexpr (CheckpointBytes<T>::value) {
      bytes_io(v.data(), n * sizeof(T));
    } else {
      for (T& e : v) item(e);
    }
  }
  template <class A, class B>
  void item(std::pair<A, B>& p) {
    item(p.first);
    item(p.second);
  }
  template <class T>
  void item(std::optional<T>& o) {
    bool has = o.has_value();
    item(has);
    if (loading_) {
      if (has) {
        o.emplace();
      } else {
        o.reset();
      }
    }
    if (has) item(*o);
  }
  template <class T>
  void item(std::set<T>& s) {
    std::vector<T> v(s.begin(), s.end());
    item(v);
    if (loading_) s = std::set<T>(v.begin(), v.end());
  }
  template <class K, class V>
  void item(std::map<K, V>& m) {
    std::vector<std::pair<K, V>> v(m.begin(), m.end());
    item(v);
    if (loading_) m = std::map<K, V>(v.begin(), v.end());
  }

  bool loading_ = false;
  std::string output_;
  std::string_view input_;
  std::size_t position_ = 0;
};

}  // namespace micpdem
