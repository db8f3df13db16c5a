#include "rigcal/io/target_yaml.h"

#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "rigcal/io/yaml_reader.h"

namespace rigcal {
namespace {

using yaml::FormatDouble;
using yaml::JoinKeys;
using yaml::LineOf;
using yaml::MapEntry;

// Largest tag size or square spacing taken for metres (see CheckPlausibleLength).
constexpr double kMaxPlausibleLengthM = 2.0;
constexpr double kMinPlausibleLengthM = 1e-3;
constexpr double kMaxPlausibleSpacingRatio = 10.0;

// A key with its optional second spelling (yac's snake_case).
struct KeySpec {
  std::string name;   // Kalibr spelling
  std::string alias;  // yac spelling, or empty
  bool required;
};

const std::vector<KeySpec>& AprilGridKeys() {
  static const std::vector<KeySpec> keys = {{"target_type", "", true},
                                            {"tagRows", "tag_rows", true},
                                            {"tagCols", "tag_cols", true},
                                            {"tagSize", "tag_size", true},
                                            {"tagSpacing", "tag_spacing", true},
                                            {"tagIdOffset", "tag_id_offset", false},
                                            {"tagBorderBits", "", false},
                                            {"id", "", false}};
  return keys;
}

const std::vector<KeySpec>& CheckerboardKeys() {
  static const std::vector<KeySpec> keys = {
      {"target_type", "", true},      {"targetRows", "", true},       {"targetCols", "", true},
      {"rowSpacingMeters", "", true}, {"colSpacingMeters", "", true}, {"id", "", false}};
  return keys;
}

const std::vector<KeySpec>& CharucoKeys() {
  static const std::vector<KeySpec> keys = {
      {"target_type", "", true},     {"squaresX", "", true},   {"squaresY", "", true},
      {"squareLength", "", true},    {"markerLength", "", true}, {"dictionary", "", true},
      {"markerIdOffset", "", false}, {"id", "", false}};
  return keys;
}

const std::vector<KeySpec>& CircleGridKeys() {
  static const std::vector<KeySpec> keys = {
      {"target_type", "", true},          {"targetRows", "", true},
      {"targetCols", "", true},           {"spacingMeters", "", true},
      {"asymmetricGrid", "", false},      {"circleDiameterMeters", "", false},
      {"id", "", false}};
  return keys;
}

std::string AcceptedKeys(const std::vector<KeySpec>& keys) {
  std::vector<std::string> names;
  for (const KeySpec& key : keys) {
    names.push_back(key.alias.empty() ? key.name : key.name + " (or " + key.alias + ")");
  }
  return JoinKeys(names);
}

// The present keys of one target mapping, resolved to their Kalibr names.
class TargetEntry {
 public:
  TargetEntry(const YAML::Node& node, std::string source, std::string prefix)
      : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {}

  // Checks the keys against `keys`, rejecting unknown, doubly spelled and
  // missing ones. `type_name` is used in the messages.
  void Resolve(const std::vector<MapEntry>& entries, const std::vector<KeySpec>& keys,
               const std::string& type_name, bool id_required) {
    for (const MapEntry& entry : entries) {
      const KeySpec* spec = nullptr;
      for (const KeySpec& key : keys) {
        if (entry.key == key.name || (!key.alias.empty() && entry.key == key.alias)) spec = &key;
      }
      if (spec == nullptr) {
        throw InputError(source_, Field(entry.key),
                         "is not a key of a target_type '" + type_name + "' board" +
                             LineOf(entry.key_node) + "; accepted keys: " + AcceptedKeys(keys));
      }
      const auto it = found_.find(spec->name);
      if (it != found_.end()) {
        throw InputError(source_, Field(entry.key),
                         "and '" + Field(it->second.key) + "' are two spellings of one key" +
                             LineOf(entry.key_node) + "; give only one of them");
      }
      found_[spec->name] = entry;
    }
    for (const KeySpec& key : keys) {
      const bool required = key.required || (key.name == "id" && id_required);
      if (required && found_.count(key.name) == 0) {
        throw InputError(source_, Field(key.name),
                         "is missing from the target_type '" + type_name + "' board" +
                             LineOf(node_) + "; required keys: " + RequiredKeys(keys, id_required));
      }
    }
  }

  bool Has(const std::string& name) const { return found_.count(name) > 0; }
  const std::string& SourceName() const { return source_; }
  bool Bool(const std::string& name) const {
    return yaml::ReadBool(found_.at(name).value, source_, FieldOf(name));
  }
  std::string String(const std::string& name, const std::string& expected) const {
    return yaml::ReadString(found_.at(name).value, source_, FieldOf(name), expected);
  }
  // The key path as the user spelled it, e.g. "targets[1].tag_size".
  std::string FieldOf(const std::string& name) const {
    const auto it = found_.find(name);
    return Field(it == found_.end() ? name : it->second.key);
  }
  std::string LineOfKey(const std::string& name) const {
    const auto it = found_.find(name);
    return it == found_.end() ? LineOf(node_) : LineOf(it->second.value);
  }
  int Int(const std::string& name, const std::string& expected) const {
    return yaml::ReadInt(found_.at(name).value, source_, FieldOf(name), expected);
  }
  double Double(const std::string& name, const std::string& expected) const {
    return yaml::ReadDouble(found_.at(name).value, source_, FieldOf(name), expected);
  }
  // Lengths in target.yaml are metres. A value above kMaxPlausibleLengthM is
  // almost surely millimetres or centimetres by mistake (tagSize: 88): an
  // error that says so, rather than a calibration off by a factor of 1000.
  void CheckPlausibleLength(const std::string& name, double metres) const {
    if (metres > 0.0 && metres < kMinPlausibleLengthM) {
      std::ostringstream problem;
      problem << "is " << metres << " m" << LineOfKey(name)
              << ", implausibly small for a printed board (at least " << kMinPlausibleLengthM
              << " m accepted); lengths in target.yaml are metres: for 88 mm write 0.088";
      throw InputError(source_, FieldOf(name), problem.str());
    }
    if (metres <= kMaxPlausibleLengthM) return;
    std::ostringstream problem;
    problem << "is " << metres << " m" << LineOfKey(name)
            << ", implausibly large for a printed board (at most " << kMaxPlausibleLengthM
            << " m accepted); lengths in target.yaml are metres: for " << metres
            << " mm write " << FormatDouble(metres / 1000.0) << ", for " << metres << " cm write "
            << FormatDouble(metres / 100.0);
    throw InputError(source_, FieldOf(name), problem.str());
  }
  // tagSpacing is a ratio of tagSize (Kalibr's prints: 0.3); above kMaxPlausibleSpacingRatio
  // it is almost surely a length in the wrong unit.
  void CheckPlausibleRatio(const std::string& name, double ratio) const {
    if (!(ratio > kMaxPlausibleSpacingRatio)) return;
    std::ostringstream problem;
    problem << "is " << ratio << LineOfKey(name) << ", implausibly large (at most "
            << kMaxPlausibleSpacingRatio
            << " accepted); tagSpacing is the gap between tags as a ratio of tagSize, not a "
               "length: for a 26.4 mm gap between 88 mm tags write 0.3";
    throw InputError(source_, FieldOf(name), problem.str());
  }
  // Re-throws a parameter Check() failure (field = Kalibr name) with the file,
  // the user's spelling of the key and its line.
  [[noreturn]] void Rethrow(const InputError& e) const {
    std::string problem = e.problem();
    const size_t semicolon = problem.find(';');
    problem.insert(semicolon == std::string::npos ? problem.size() : semicolon,
                   LineOfKey(e.field()));
    throw InputError(source_, FieldOf(e.field()), problem);
  }

 private:
  std::string Field(const std::string& key) const { return prefix_ + key; }
  static std::string RequiredKeys(const std::vector<KeySpec>& keys, bool id_required) {
    std::vector<std::string> names;
    for (const KeySpec& key : keys) {
      if (key.required || (key.name == "id" && id_required)) names.push_back(key.name);
    }
    return JoinKeys(names);
  }

  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  std::map<std::string, MapEntry> found_;
};

constexpr const char* kTargetTypes = "'aprilgrid', 'checkerboard', 'charuco' or 'circlegrid'";

Board ParseCharuco(const TargetEntry& target, int id) {
  const char* const kCount = "an integer >= 3";
  const char* const kPositive = "a positive number (metres)";
  CharucoParams params;
  params.squares_x = target.Int("squaresX", kCount);
  params.squares_y = target.Int("squaresY", kCount);
  params.square_length = target.Double("squareLength", kPositive);
  params.marker_length = target.Double("markerLength", kPositive);
  params.dictionary = target.String("dictionary", "an OpenCV dictionary name, e.g. DICT_6X6_250");
  if (target.Has("markerIdOffset")) {
    params.marker_id_offset = target.Int("markerIdOffset", "an integer marker id >= 0");
  }
  target.CheckPlausibleLength("squareLength", params.square_length);
  target.CheckPlausibleLength("markerLength", params.marker_length);
  try {
    return MakeCharucoBoard(params, id);
  } catch (const InputError& e) {
    target.Rethrow(e);
  }
}

Board ParseCircleGrid(const TargetEntry& target, int id) {
  const char* const kCount = "an integer >= 2";
  CircleGridParams params;
  params.rows = target.Int("targetRows", kCount);
  params.cols = target.Int("targetCols", kCount);
  params.spacing = target.Double("spacingMeters", "a positive number (metres)");
  if (target.Has("asymmetricGrid")) params.asymmetric = target.Bool("asymmetricGrid");
  if (target.Has("circleDiameterMeters")) {
    params.diameter = target.Double("circleDiameterMeters", "a positive number (metres)");
    if (!(params.diameter > 0.0)) {
      throw InputError(target.SourceName(), target.FieldOf("circleDiameterMeters"),
                       "is " + FormatDouble(params.diameter) + target.LineOfKey("circleDiameterMeters") +
                           "; expected a positive number of metres (or leave the key out for "
                           "half the distance between neighbouring circles)");
    }
    target.CheckPlausibleLength("circleDiameterMeters", params.diameter);
  }
  target.CheckPlausibleLength("spacingMeters", params.spacing);
  try {
    return MakeCircleGrid(params, id);
  } catch (const InputError& e) {
    target.Rethrow(e);
  }
}

Board ParseTarget(const YAML::Node& node, const std::string& source, const std::string& field,
                  bool in_list) {
  const std::string prefix = field.empty() ? "" : field + ".";
  const std::vector<MapEntry> entries = yaml::ReadMapping(
      node, source, field, "a mapping with target_type and the board's parameters");
  const YAML::Node* type_node = nullptr;
  for (const MapEntry& entry : entries) {
    if (entry.key == "target_type") type_node = &entry.value;
  }
  if (type_node == nullptr) {
    throw InputError(source, prefix + "target_type",
                     "is missing" + LineOf(node) + "; expected " + kTargetTypes);
  }
  const std::string type =
      yaml::ReadString(*type_node, source, prefix + "target_type", kTargetTypes);
  TargetEntry target(node, source, prefix);
  const char* const kIdExpected = "an integer board id >= 0";
  if (type == "aprilgrid") {
    target.Resolve(entries, AprilGridKeys(), "aprilgrid", in_list);
    const char* const kCount = "an integer >= 2";
    const char* const kPositive = "a positive number";
    AprilGridParams params;
    params.tag_rows = target.Int("tagRows", kCount);
    params.tag_cols = target.Int("tagCols", kCount);
    params.tag_size = target.Double("tagSize", std::string(kPositive) + " (metres)");
    params.tag_spacing =
        target.Double("tagSpacing", std::string(kPositive) + " (ratio of tagSize, e.g. 0.3)");
    if (target.Has("tagIdOffset")) {
      params.tag_id_offset = target.Int("tagIdOffset", "an integer tag id >= 0");
    }
    if (target.Has("tagBorderBits")) {
      params.tag_border_bits = target.Int("tagBorderBits", "1 or 2");
    }
    const int id = target.Has("id") ? target.Int("id", kIdExpected) : 0;
    target.CheckPlausibleLength("tagSize", params.tag_size);
    target.CheckPlausibleRatio("tagSpacing", params.tag_spacing);
    try {
      return MakeAprilGrid(params, id);
    } catch (const InputError& e) {
      target.Rethrow(e);
    }
  }
  if (type == "checkerboard") {
    target.Resolve(entries, CheckerboardKeys(), "checkerboard", in_list);
    const char* const kCount = "an integer >= 2";
    const char* const kPositive = "a positive number (metres)";
    CheckerboardParams params;
    params.rows = target.Int("targetRows", kCount);
    params.cols = target.Int("targetCols", kCount);
    params.row_spacing = target.Double("rowSpacingMeters", kPositive);
    params.col_spacing = target.Double("colSpacingMeters", kPositive);
    const int id = target.Has("id") ? target.Int("id", kIdExpected) : 0;
    target.CheckPlausibleLength("rowSpacingMeters", params.row_spacing);
    target.CheckPlausibleLength("colSpacingMeters", params.col_spacing);
    try {
      return MakeCheckerboard(params, id);
    } catch (const InputError& e) {
      target.Rethrow(e);
    }
  }
  if (type == "charuco") {
    target.Resolve(entries, CharucoKeys(), "charuco", in_list);
    return ParseCharuco(target, target.Has("id") ? target.Int("id", kIdExpected) : 0);
  }
  if (type == "circlegrid") {
    target.Resolve(entries, CircleGridKeys(), "circlegrid", in_list);
    return ParseCircleGrid(target, target.Has("id") ? target.Int("id", kIdExpected) : 0);
  }
  throw InputError(source, prefix + "target_type",
                   "is '" + type + "'" + LineOf(*type_node) + "; rigcal supports " +
                       kTargetTypes);
}

void WriteBoard(const Board& board, const std::string& indent, bool with_ids,
                std::ostringstream& out) {
  // The first line of a list entry carries the "- " marker, given in `indent`.
  std::string pad = indent;
  const auto line = [&](const std::string& text) {
    out << pad << text << "\n";
    pad = std::string(indent.size(), ' ');
  };
  if (with_ids) line("id: " + std::to_string(board.id()));
  if (board.IsAprilGrid()) {
    const AprilGridParams& p = board.aprilgrid();
    line("target_type: 'aprilgrid'");
    line("tagCols: " + std::to_string(p.tag_cols));
    line("tagRows: " + std::to_string(p.tag_rows));
    line("tagSize: " + FormatDouble(p.tag_size) + "      # metres");
    line("tagSpacing: " + FormatDouble(p.tag_spacing) + "   # ratio of tagSize");
    if (with_ids) line("tagIdOffset: " + std::to_string(p.tag_id_offset));
    if (p.tag_border_bits != 2) {
      line("tagBorderBits: " + std::to_string(p.tag_border_bits) + "   # rigcal: 1-bit tag border");
    }
  } else if (board.IsCharuco()) {
    const CharucoParams& p = board.charuco();
    line("target_type: 'charuco'");
    line("squaresX: " + std::to_string(p.squares_x));
    line("squaresY: " + std::to_string(p.squares_y));
    line("squareLength: " + FormatDouble(p.square_length) + "   # metres");
    line("markerLength: " + FormatDouble(p.marker_length) + "   # metres");
    line("dictionary: " + p.dictionary);
    if (p.marker_id_offset != 0) line("markerIdOffset: " + std::to_string(p.marker_id_offset));
  } else if (board.IsCircleGrid()) {
    const CircleGridParams& p = board.circlegrid();
    line("target_type: 'circlegrid'");
    line("targetCols: " + std::to_string(p.cols));
    line("targetRows: " + std::to_string(p.rows));
    line("spacingMeters: " + FormatDouble(p.spacing));
    line(std::string("asymmetricGrid: ") + (p.asymmetric ? "true" : "false"));
    if (p.diameter > 0.0) line("circleDiameterMeters: " + FormatDouble(p.diameter));
  } else {
    const CheckerboardParams& p = board.checkerboard();
    line("target_type: 'checkerboard'");
    line("targetCols: " + std::to_string(p.cols));
    line("targetRows: " + std::to_string(p.rows));
    line("rowSpacingMeters: " + FormatDouble(p.row_spacing));
    line("colSpacingMeters: " + FormatDouble(p.col_spacing));
  }
}

}  // namespace

TargetSet ParseTargetYaml(const std::string& yaml_text, const std::string& source_name) {
  const YAML::Node root = yaml::LoadYaml(yaml_text, source_name);
  const std::vector<MapEntry> entries = yaml::ReadMapping(
      root, source_name, "",
      "a mapping with target_type (one board) or targets (a list of boards)");
  const MapEntry* targets = nullptr;
  for (const MapEntry& entry : entries) {
    if (entry.key == "targets") targets = &entry;
  }
  if (targets == nullptr) return TargetSet({ParseTarget(root, source_name, "", false)});

  for (const MapEntry& entry : entries) {
    if (entry.key != "targets") {
      throw InputError(source_name, entry.key,
                       "is not allowed next to 'targets'" + LineOf(entry.key_node) +
                           "; put each board's keys inside its entry of the targets list");
    }
  }
  if (!targets->value.IsSequence() || targets->value.size() == 0) {
    throw InputError(source_name, "targets",
                     "is not a non-empty list" + LineOf(targets->value) +
                         "; expected a list of boards, each with id and target_type");
  }
  std::vector<Board> boards;
  for (size_t i = 0; i < targets->value.size(); ++i) {
    boards.push_back(
        ParseTarget(targets->value[i], source_name, "targets[" + std::to_string(i) + "]", true));
  }
  try {
    return TargetSet(std::move(boards));
  } catch (const InputError& e) {
    throw InputError(source_name, e.field(), e.problem());
  }
}

TargetSet ReadTargetYaml(const std::string& path) {
  return ParseTargetYaml(ReadFileToString(path), path);
}

std::string TargetYamlToString(const TargetSet& targets) {
  RIGCAL_CHECK(!targets.empty()) << "no boards to write";
  std::ostringstream out;
  out << "# Calibration target(s), Kalibr target.yaml format (written by rigcal).\n";
  const Board& first = targets.board(0);
  const bool plain = targets.NumBoards() == 1 && first.id() == 0 &&
                     (!first.IsAprilGrid() || first.FirstTagId() == 0);
  if (plain) {
    WriteBoard(first, "", false, out);
  } else {
    out << "targets:\n";
    for (const Board& board : targets.boards()) WriteBoard(board, "  - ", true, out);
  }
  return out.str();
}

void WriteTargetYaml(const std::string& path, const TargetSet& targets) {
  WriteFileAtomically(path, TargetYamlToString(targets));
}

}  // namespace rigcal
