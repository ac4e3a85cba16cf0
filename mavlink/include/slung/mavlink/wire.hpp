#pragma once
// Little-endian field (de)serialisation for the typed messages (messages.hpp). Every message
// lists its fields once, in wire order, in a static `fields(msg, io)` that calls
// io("field_name", msg.field) for each; WireWriter and WireReader walk that list, so the encoder
// and the decoder cannot disagree about the layout, and the names (common.xml's) let tests and
// logs visit a message field by field.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

namespace slung::mavlink {

namespace detail {
template <class T>
using Bits = std::conditional_t<sizeof(T) == 1, std::uint8_t,
             std::conditional_t<sizeof(T) == 2, std::uint16_t,
             std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
}  // namespace detail

/// Writes fields one after another into a payload buffer (little-endian, no padding).
class WireWriter {
 public:
  explicit WireWriter(std::span<std::uint8_t> out) noexcept : out_(out) {}

  template <class T>
    requires std::is_arithmetic_v<T>
  void operator()(const char*, const T& value) noexcept {
    auto bits = std::bit_cast<detail::Bits<T>>(value);
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      out_[pos_++] = static_cast<std::uint8_t>(bits & 0xFF);
      if constexpr (sizeof(T) > 1) bits = static_cast<detail::Bits<T>>(bits >> 8);
    }
  }
  template <class T, std::size_t N>
  void operator()(const char* name, const std::array<T, N>& values) noexcept {
    for (const T& v : values) (*this)(name, v);
  }
  std::size_t size() const noexcept { return pos_; }

 private:
  std::span<std::uint8_t> out_;
  std::size_t pos_ = 0;
};

/// Reads fields one after another from a payload buffer that holds the message's full length
/// (the frame decoder zero-fills what the sender truncated).
class WireReader {
 public:
  explicit WireReader(std::span<const std::uint8_t> in) noexcept : in_(in) {}

  template <class T>
    requires std::is_arithmetic_v<T>
  void operator()(const char*, T& value) noexcept {
    detail::Bits<T> bits = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      bits = static_cast<detail::Bits<T>>(bits | (static_cast<detail::Bits<T>>(in_[pos_++]) << (8 * i)));
    }
    value = std::bit_cast<T>(bits);
  }
  template <class T, std::size_t N>
  void operator()(const char* name, std::array<T, N>& values) noexcept {
    for (T& v : values) (*this)(name, v);
  }
  std::size_t size() const noexcept { return pos_; }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
};

/// Counts a message's bytes (used to check each struct's declared length at compile time).
class WireSizer {
 public:
  template <class T>
    requires std::is_arithmetic_v<T>
  constexpr void operator()(const char*, const T&) noexcept { size_ += sizeof(T); }
  template <class T, std::size_t N>
  constexpr void operator()(const char*, const std::array<T, N>&) noexcept { size_ += sizeof(T) * N; }
  constexpr std::size_t size() const noexcept { return size_; }

 private:
  std::size_t size_ = 0;
};

}  // namespace slung::mavlink
