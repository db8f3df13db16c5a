// The Parse beside an enum's Name function: the value among `values` whose name is `name`.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>

namespace rigcal {

template <typename Enum>
std::optional<Enum> ParseByName(const std::string& name, std::initializer_list<Enum> values,
                                const char* (*name_of)(Enum)) {
  for (Enum value : values) {
    if (name == name_of(value)) return value;
  }
  return std::nullopt;
}

}  // namespace rigcal
