#include "slung/mavlink/messages.hpp"

#include <algorithm>

namespace slung::mavlink {
namespace {

template <class M>
constexpr MessageInfo infoOf() {
  return {M::kId, M::kCrcExtra, static_cast<std::uint8_t>(M::kBaseLength),
          static_cast<std::uint8_t>(M::kLength), M::kName};
}

template <class... M>
constexpr auto tableOf(std::tuple<M...>*) {
  return std::array<MessageInfo, sizeof...(M)>{infoOf<M>()...};
}

// MessageTypes is listed by increasing id (checked below) for the binary search in findMessage.
constexpr auto kMessages = tableOf(static_cast<MessageTypes*>(nullptr));
static_assert(std::is_sorted(kMessages.begin(), kMessages.end(),
                             [](const MessageInfo& a, const MessageInfo& b) { return a.id < b.id; }));

}  // namespace

const MessageInfo* findMessage(std::uint32_t msgid) noexcept {
  const auto it = std::lower_bound(kMessages.begin(), kMessages.end(), msgid,
                                   [](const MessageInfo& m, std::uint32_t id) { return m.id < id; });
  return (it != kMessages.end() && it->id == msgid) ? &*it : nullptr;
}

std::span<const MessageInfo> knownMessages() noexcept { return kMessages; }

}  // namespace slung::mavlink
