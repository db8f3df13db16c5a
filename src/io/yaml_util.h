// Private helpers shared by the YAML readers and writers of the io module:
// strict typed access to yaml-cpp nodes that turns every problem into one
// InputError naming the file, the key path and what is expected.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

namespace rigcal::io_internal {

// Parses YAML text. Throws InputError(source, "", ...) with yaml-cpp's line
// and column on a syntax error, and when the document is empty.
YAML::Node LoadYaml(const std::string& text, const std::string& source);

// " (line N)" for nodes that came from a parsed document, "" otherwise.
std::string LineOf(const YAML::Node& node);

// A mapping's entries in file order, checked for non-scalar and duplicate keys.
struct MapEntry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};
// Throws InputError(source, field, ...) unless `node` is a mapping with
// distinct scalar keys; `expected` describes what the mapping should hold.
std::vector<MapEntry> ReadMapping(const YAML::Node& node, const std::string& source,
                                  const std::string& field, const std::string& expected);

// "a, b, c" of a list of keys.
std::string JoinKeys(const std::vector<std::string>& keys);

// Typed scalars. `field` is the full key path used in the error message.
int ReadInt(const YAML::Node& node, const std::string& source, const std::string& field,
            const std::string& expected);
double ReadDouble(const YAML::Node& node, const std::string& source, const std::string& field,
                  const std::string& expected);
std::string ReadString(const YAML::Node& node, const std::string& source, const std::string& field,
                       const std::string& expected);
// A sequence of exactly `size` numbers.
std::vector<double> ReadDoubleList(const YAML::Node& node, const std::string& source,
                                   const std::string& field, size_t size,
                                   const std::string& expected);

// Shortest decimal text that parses back to exactly `value` (at most 17
// significant digits), always with a '.' in the mantissa and a signed
// exponent ("1.0e-05"), so that YAML 1.1 readers (PyYAML, Kalibr) read a
// float. CheckError for non-finite values.
std::string FormatDouble(double value);

}  // namespace rigcal::io_internal
