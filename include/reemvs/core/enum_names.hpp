#pragma once
// One name table per enum.  The scenario reader and writer, trace.csv and
// metrics.json all spell an enum's values from its table, so a name cannot
// differ between what is read and what is written.  An enum E takes part by
// declaring, next to it, `constexpr const auto& enumNames(E)` that returns its
// array of EnumName<E>
// (found by argument-dependent lookup).
#include <optional>
#include <string>
#include <string_view>

namespace reemvs {

template <class E>
struct EnumName {
  E value;
  const char* name;  // a literal: null-terminated, lives for the program
};

template <class E>
constexpr const char* nameOf(E v) {
  for (const auto& n : enumNames(E{}))
    if (n.value == v) return n.name;
  return "?";
}

template <class E>
std::optional<E> enumFromName(std::string_view s) {
  for (const auto& n : enumNames(E{}))
    if (s == n.name) return n.value;
  return std::nullopt;
}

// "a, b, c": the names, for messages.
template <class E>
std::string enumNameList() {
  std::string out;
  for (const auto& n : enumNames(E{})) out += (out.empty() ? "" : ", ") + std::string(n.name);
  return out;
}

}  // namespace reemvs
