#include "rigcal/io/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "rigcal/util/error.h"
#include "rigcal/util/atomic_file.h"

namespace rigcal::yaml {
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

// Parses YAML text once. Throws InputError(source, "", ...) with yaml-cpp's line and column
// on a syntax error.
YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source, "",
                     "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(source, "", std::string("cannot parse YAML: ") + e.what());
  }
}

bool IsEmptyDocument(const YAML::Node& root) { return !root.IsDefined() || root.IsNull(); }

}  // namespace

YAML::Node LoadYaml(const std::string& text, const std::string& source) {
  const YAML::Node root = ParseYaml(text, source);
  if (IsEmptyDocument(root)) {
    throw InputError(source, "", "the file is empty; expected a YAML mapping");
  }
  return root;
}

YAML::Node LoadYamlFile(const std::string& path, bool allow_empty) {
  const std::string text = ReadFileToString(path);
  if (!allow_empty) return LoadYaml(text, path);
  const YAML::Node root = ParseYaml(text, path);
  return IsEmptyDocument(root) ? YAML::Node(YAML::NodeType::Null) : root;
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

long long ReadInt64(const YAML::Node& node, const std::string& source, const std::string& field,
                    const std::string& expected) {
  if (!node.IsScalar()) ThrowWrongType(node, source, field, expected);
  try {
    return node.as<long long>();
  } catch (const YAML::Exception&) {
    ThrowWrongType(node, source, field, expected);
  }
}

bool ReadBool(const YAML::Node& node, const std::string& source, const std::string& field) {
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    ThrowWrongType(node, source, field, "true or false");
  }
  return value;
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

StrictMap::StrictMap(const YAML::Node& node, const std::string& source, const std::string& path,
                     const std::vector<std::string>& allowed)
    : source_(source), path_(path) {
  const std::string expected = "a mapping with keys " + JoinKeys(allowed);
  if (!node.IsMap()) ThrowWrongType(node, source, path.empty() ? "(top level)" : path, expected);
  for (const MapEntry& entry : ReadMapping(node, source, path, expected)) {
    if (std::find(allowed.begin(), allowed.end(), entry.key) == allowed.end()) {
      throw InputError(source, Field(entry.key),
                       "unknown key" + LineOf(entry.key_node) + "; accepted keys: " +
                           JoinKeys(allowed));
    }
    entries_[entry.key] = entry.value;
  }
}

std::string StrictMap::Field(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool StrictMap::Has(const std::string& key) const { return entries_.count(key) > 0; }

YAML::Node StrictMap::Get(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) throw InputError(source_, Field(key), "missing key");
  return it->second;
}

double StrictMap::Double(const std::string& key, double fallback, bool required) const {
  if (!Has(key) && !required) return fallback;
  return ReadDouble(Get(key), source_, Field(key), "a finite number");
}

long long StrictMap::Int(const std::string& key, long long fallback, bool required) const {
  if (!Has(key) && !required) return fallback;
  return ReadInt64(Get(key), source_, Field(key), "an integer");
}

std::string StrictMap::String(const std::string& key) const {
  return ReadString(Get(key), source_, Field(key), "a text value");
}

std::vector<double> StrictMap::List(const std::string& key, size_t size) const {
  return ReadDoubleList(Get(key), source_, Field(key), size,
                        "a list of " + std::to_string(size) + " numbers");
}

std::vector<int> StrictMap::IntList(const std::string& key) const {
  if (!Has(key)) return {};
  const YAML::Node node = Get(key);
  if (!node.IsSequence()) ThrowWrongType(node, source_, Field(key), "a list of integers");
  std::vector<int> values;
  for (size_t i = 0; i < node.size(); ++i) {
    values.push_back(ReadInt(node[i], source_, Field(key) + "[" + std::to_string(i) + "]",
                             "an integer"));
  }
  return values;
}

Eigen::Vector3d StrictMap::Vector3(const std::string& key, const Eigen::Vector3d& fallback) const {
  if (!Has(key)) return fallback;
  const std::vector<double> v = List(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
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

}  // namespace rigcal::yaml
