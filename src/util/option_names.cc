#include "rigcal/util/option_names.h"

#include <utility>

namespace rigcal {
namespace {

std::map<std::string, std::string>& Names() {
  static std::map<std::string, std::string> names;
  return names;
}

}  // namespace

std::string OptionName(const std::string& key) {
  const auto it = Names().find(key);
  return it == Names().end() ? key : it->second;
}

void SetOptionNames(std::map<std::string, std::string> names) { Names() = std::move(names); }

}  // namespace rigcal
