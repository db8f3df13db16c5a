// rigcal's one strict YAML reader, used for every YAML file it reads
// (target.yaml, camchain.yaml, scene files, simulate configs): typed access to
// yaml-cpp nodes that turns every problem into one InputError naming the file,
// the key path, the line and what is expected. Unknown and duplicate keys are
// errors, not ignored: a misspelt key would otherwise silently fall back to
// its default.
#pragma once

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

namespace rigcal::yaml {

// Parses YAML text. Throws InputError(source, "", ...) with yaml-cpp's line
// and column on a syntax error, and when the document is empty.
YAML::Node LoadYaml(const std::string& text, const std::string& source);
// Reads and parses the file `path` (InputError when it cannot be read). With
// `allow_empty`, an empty document gives a Null node instead of an error.
YAML::Node LoadYamlFile(const std::string& path, bool allow_empty = false);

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
long long ReadInt64(const YAML::Node& node, const std::string& source, const std::string& field,
                    const std::string& expected);
bool ReadBool(const YAML::Node& node, const std::string& source, const std::string& field);
double ReadDouble(const YAML::Node& node, const std::string& source, const std::string& field,
                  const std::string& expected);
std::string ReadString(const YAML::Node& node, const std::string& source, const std::string& field,
                       const std::string& expected);
// A sequence of exactly `size` numbers.
std::vector<double> ReadDoubleList(const YAML::Node& node, const std::string& source,
                                   const std::string& field, size_t size,
                                   const std::string& expected);

// One mapping whose keys must all be in `allowed` (others: "unknown key ...;
// accepted keys: ..."), read by key with typed getters. `path` is the
// mapping's key path ("" at the top level), prefixed to every field named in
// an error.
class StrictMap {
 public:
  StrictMap(const YAML::Node& node, const std::string& source, const std::string& path,
            const std::vector<std::string>& allowed);

  // `key` with the mapping's path: "boards[0].size".
  std::string Field(const std::string& key) const;
  bool Has(const std::string& key) const;
  // The value of `key`; InputError "missing key" when absent.
  YAML::Node Get(const std::string& key) const;

  // Typed values; an absent key gives `fallback` unless `required`.
  double Double(const std::string& key, double fallback, bool required = false) const;
  long long Int(const std::string& key, long long fallback, bool required = false) const;
  std::string String(const std::string& key) const;
  // Exactly `size` numbers.
  std::vector<double> List(const std::string& key, size_t size) const;
  // Integers, any count; empty when the key is absent.
  std::vector<int> IntList(const std::string& key) const;
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& fallback) const;

 private:
  std::string source_;
  std::string path_;
  std::map<std::string, YAML::Node> entries_;
};

// Shortest decimal text that parses back to exactly `value` (at most 17
// significant digits), always with a '.' in the mantissa and a signed
// exponent ("1.0e-05"), so that YAML 1.1 readers (PyYAML, Kalibr) read a
// float. CheckError for non-finite values.
std::string FormatDouble(double value);

}  // namespace rigcal::yaml
