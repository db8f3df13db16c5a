#include "yaml_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "rigcal/util/error.h"

namespace rigcal::io_internal {
namespace {

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

[[noreturn]] void ThrowWrongType(const YAML::Node& node, const std::string& source,
                                 const std::string& field, const std::string& expected) {
  throw InputError(source, field, "is " + Describe(node) + LineOf(node) + "; expected " + expected);
}

}  // namespace

YAML::Node LoadYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source, "",
                     "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(source, "", std::string("cannot parse YAML: ") + e.what());
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw InputError(source, "", "the file is empty; expected a YAML mapping");
  }
  return root;
}

std::string LineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return "";
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return " (line " + std::to_string(mark.line + 1) + ")";
}

std::vector<MapEntry> ReadMapping(const YAML::Node& node, const std::string& source,
                                  const std::string& field, const std::string& expected) {
  if (!node.IsMap()) ThrowWrongType(node, source, field, expected);
  std::vector<MapEntry> entries;
  std::set<std::string> seen;
  for (const auto& item : node) {
    const std::string prefix = field.empty() ? "" : field + ".";
    if (!item.first.IsScalar()) {
      throw InputError(source, field,
                       "has a key that is " + Describe(item.first) + LineOf(item.first) +
                           "; expected plain text keys");
    }
    const std::string key = item.first.Scalar();
    if (!seen.insert(key).second) {
      throw InputError(source, prefix + key, "is given twice" + LineOf(item.first) + "; keep one");
    }
    entries.push_back({key, item.first, item.second});
  }
  return entries;
}

std::string JoinKeys(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& key : keys) out += (out.empty() ? "" : ", ") + key;
  return out;
}

int ReadInt(const YAML::Node& node, const std::string& source, const std::string& field,
            const std::string& expected) {
  if (!node.IsScalar()) ThrowWrongType(node, source, field, expected);
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    ThrowWrongType(node, source, field, expected);
  }
}

double ReadDouble(const YAML::Node& node, const std::string& source, const std::string& field,
                  const std::string& expected) {
  if (!node.IsScalar()) ThrowWrongType(node, source, field, expected);
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    ThrowWrongType(node, source, field, expected);
  }
  if (!std::isfinite(value)) ThrowWrongType(node, source, field, expected);
  return value;
}

std::string ReadString(const YAML::Node& node, const std::string& source, const std::string& field,
                       const std::string& expected) {
  if (!node.IsScalar()) ThrowWrongType(node, source, field, expected);
  return node.Scalar();
}

std::vector<double> ReadDoubleList(const YAML::Node& node, const std::string& source,
                                   const std::string& field, size_t size,
                                   const std::string& expected) {
  if (!node.IsSequence()) ThrowWrongType(node, source, field, expected);
  if (node.size() != size) {
    throw InputError(
        source, field,
        "has " + std::to_string(node.size()) + " values" + LineOf(node) + "; expected " + expected);
  }
  std::vector<double> values;
  for (size_t i = 0; i < size; ++i) {
    values.push_back(ReadDouble(node[i], source, field + "[" + std::to_string(i) + "]",
                                "a number (" + expected + ")"));
  }
  return values;
}

std::string FormatDouble(double value) {
  RIGCAL_CHECK(std::isfinite(value)) << "cannot write non-finite value " << value;
  char buffer[64];
  // Fewest significant digits that read back exactly.
  int digits = 1;
  for (; digits < 17; ++digits) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
  const double magnitude = std::abs(value);
  if (magnitude == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15)) {
    // Plain notation for everyday magnitudes: 240.0 rather than 2.4e+02.
    const int exponent =
        static_cast<int>(std::floor(std::log10(magnitude == 0.0 ? 1.0 : magnitude)));
    const int decimals = std::max(0, digits - 1 - exponent);
    char fixed[64];
    std::snprintf(fixed, sizeof(fixed), "%.*f", decimals, value);
    if (std::strtod(fixed, nullptr) == value) std::snprintf(buffer, sizeof(buffer), "%s", fixed);
  }
  std::string text(buffer);
  const size_t e = text.find('e');
  const std::string mantissa = text.substr(0, e);
  if (mantissa.find('.') == std::string::npos) {
    text.insert(e == std::string::npos ? text.size() : e, ".0");
  }
  return text;
}

}  // namespace rigcal::io_internal
