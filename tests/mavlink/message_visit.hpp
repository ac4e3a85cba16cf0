#pragma once
// Test helpers that walk a message's fields by name (messages.hpp's fields()): random values,
// a JSON view (common.xml names, 64-bit integers as decimal strings), and JSON → message.
#include "slung/mavlink/frame.hpp"
#include "slung/mavlink/messages.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

namespace slung::mavlink::test {

/// Calls f.template operator()<M>() for every message type.
template <class F>
void forEachMessageType(F&& f) {
  std::apply([&](auto... m) { (f.template operator()<decltype(m)>(), ...); }, MessageTypes{});
}

/// Fills every field with a random value (floats finite, texts printable).
struct Randomise {
  std::mt19937_64& rng;
  template <class T>
  void operator()(const char*, T& v) {
    if constexpr (std::is_floating_point_v<T>) {
      v = static_cast<T>(std::uniform_real_distribution<double>(-1000.0, 1000.0)(rng));
    } else if constexpr (std::is_same_v<T, char>) {
      v = static_cast<char>(std::uniform_int_distribution<int>(32, 126)(rng));
    } else {
      v = static_cast<T>(rng());
    }
  }
  template <class T, std::size_t N>
  void operator()(const char* name, std::array<T, N>& a) {
    for (auto& x : a) (*this)(name, x);
  }
};

template <class T>
nlohmann::json jsonValue(const T& v) {
  if constexpr (std::is_same_v<T, std::int64_t> || std::is_same_v<T, std::uint64_t>) {
    return std::to_string(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    return static_cast<double>(v);
  } else {
    return v;
  }
}

struct ToJson {
  nlohmann::json& j;
  template <class T>
  void operator()(const char* name, const T& v) { j[name] = jsonValue(v); }
  template <std::size_t N>
  void operator()(const char* name, const std::array<char, N>& a) { j[name] = std::string(getText(a)); }
  template <class T, std::size_t N>
  void operator()(const char* name, const std::array<T, N>& a) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& x : a) arr.push_back(jsonValue(x));
    j[name] = arr;
  }
};

template <class M>
nlohmann::json toJson(const M& m) {
  nlohmann::json j = nlohmann::json::object();
  ToJson v{j};
  M::fields(m, v);
  return j;
}

template <class M>
M randomMessage(std::mt19937_64& rng) {
  M m{};
  Randomise r{rng};
  M::fields(m, r);
  return m;
}

/// `m` with the last `zero_bytes` bytes of its payload zeroed (a payload the sender truncates
/// in the middle of a field or of the extensions).
template <class M>
M withZeroTail(const M& m, std::size_t zero_bytes) {
  std::array<std::uint8_t, M::kLength> payload{};
  encodePayload(m, payload);
  for (std::size_t i = 0; i < zero_bytes && i < payload.size(); ++i) payload[payload.size() - 1 - i] = 0;
  Frame f;
  f.msgid = M::kId;
  std::copy(payload.begin(), payload.end(), f.payload.begin());
  M out{};
  decode(f, out);
  return out;
}

/// Bytes → lowercase hex and back.
std::string toHex(const std::uint8_t* data, std::size_t n);
std::vector<std::uint8_t> fromHex(const std::string& hex);

}  // namespace slung::mavlink::test
