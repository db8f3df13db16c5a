#include "rigcal/cli/config_file.h"

#include <algorithm>
#include <iterator>
#include <memory>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "rigcal/io/yaml_reader.h"
#include "rigcal/util/closest_name.h"

namespace rigcal::cli {
namespace {

// The positional DATASET is `dataset` in a config file.
constexpr const char* kPositionalName = "DATASET";
constexpr const char* kPositionalKey = "dataset";

// Reads YAML mappings for CLI11 (CLI::Config): each key becomes the option "--key".
class YamlConfig : public CLI::Config {
 public:
  YamlConfig(const CLI::App* app, ConfigKeys* read) : app_(app), read_(read) {}

  std::string to_config(const CLI::App*, bool, bool, std::string) const override {
    return "";  // rigcal writes its config files itself (ConfigYaml)
  }

  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    const CLI::Option* config = app_->get_config_ptr();
    const std::string file = config->results().empty() ? "--config" : config->results().back();
    read_->file = file;
    const std::string text(std::istreambuf_iterator<char>(input), {});
    const YAML::Node root = yaml::LoadYaml(text, file);
    const std::vector<std::string> keys = Keys();
    std::vector<CLI::ConfigItem> items;
    for (const yaml::MapEntry& e :
         yaml::ReadMapping(root, file, "", "a mapping of options (flags without the dashes)")) {
      if (std::find(keys.begin(), keys.end(), e.key) == keys.end()) {
        throw InputError(file, e.key,
                         "is not an option of '" + app_->get_name() + "'" + yaml::LineOf(e.key_node) +
                             DidYouMean(e.key, keys) + " (accepted keys: " + yaml::JoinKeys(keys) +
                             ")");
      }
      CLI::ConfigItem item;
      item.name = e.key == kPositionalKey ? kPositionalName : e.key;
      if (e.value.IsScalar()) {
        item.inputs.push_back(e.value.Scalar());
      } else if (e.value.IsSequence() && e.value.size() > 0) {
        for (const YAML::Node& v : e.value) {
          if (!v.IsScalar()) {
            throw InputError(file, e.key, "holds a nested value" + yaml::LineOf(v) +
                                              "; expected a value or a list of values");
          }
          item.inputs.push_back(v.Scalar());
        }
      } else if (e.value.IsMap()) {
        throw InputError(file, e.key, "holds a mapping" + yaml::LineOf(e.key_node) +
                                          "; expected a value or a list of values");
      } else {
        throw InputError(file, e.key, "has no value" + yaml::LineOf(e.key_node) +
                                          "; expected a value or a list of values");
      }
      CheckNumbers(file, e, item);
      read_->keys.insert(e.key);
      items.push_back(std::move(item));
    }
    return items;
  }

 private:
  // The keys a config file may set: every configurable option but --help and --config.
  std::vector<std::string> Keys() const {
    std::vector<std::string> keys;
    for (const CLI::Option* option : app_->get_options()) {
      if (!option->get_configurable() || option == app_->get_help_ptr()) continue;
      if (option->get_name() == kPositionalName) keys.push_back(kPositionalKey);
      for (const std::string& name : option->get_lnames()) keys.push_back(name);
    }
    return keys;
  }

  // A value of a numeric option that does not read as one is the file's error (CLI11 would
  // report it as the flag's).
  void CheckNumbers(const std::string& file, const yaml::MapEntry& e,
                    const CLI::ConfigItem& item) const {
    const CLI::Option* option = app_->get_option_no_throw("--" + e.key);
    if (option == nullptr) return;
    const std::string type = option->get_type_name();
    const bool integer = type == "INT" || type == "UINT";
    if (!integer && type != "FLOAT") return;
    for (const std::string& v : item.inputs) {
      size_t used = 0;
      try {
        if (integer) {
          std::stoll(v, &used);
        } else {
          std::stod(v, &used);
        }
      } catch (const std::exception&) {
        used = 0;
      }
      if (v.empty() || used != v.size()) {
        throw InputError(file, e.key,
                         "is '" + v + "'" + yaml::LineOf(e.value) + "; expected " +
                             (integer ? "an integer" : "a number"));
      }
    }
  }

  const CLI::App* app_;
  ConfigKeys* read_;
};

bool OnCommandLine(const std::string& flag, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == flag || arg.rfind(flag + "=", 0) == 0) return true;
  }
  return false;
}

}  // namespace

void AddConfigOption(CLI::App& app, ConfigKeys* read) {
  app.set_config("--config", "",
                 "YAML file of options, keys = flags without the dashes (results.json's "
                 "provenance.options; every run writes OUTDIR/config.yaml); flags given here win");
  app.config_formatter(std::make_shared<YamlConfig>(&app, read));
}

std::string ConfigYaml(const std::vector<RunProvenance::Option>& options,
                       const std::string& header) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  for (const RunProvenance::Option& o : options) {
    out << YAML::Key << o.key << YAML::Value;
    if (o.list || o.values.size() != 1) {
      out << YAML::Flow << YAML::BeginSeq;
      for (const std::string& v : o.values) out << v;
      out << YAML::EndSeq;
    } else if (o.number) {
      out << o.values[0];
    } else {
      out << YAML::DoubleQuoted << o.values[0];
    }
  }
  out << YAML::EndMap;
  std::ostringstream text;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) text << "# " << line << "\n";
  text << out.c_str() << "\n";
  return text.str();
}

void RethrowNamingConfigFile(const InputError& e, const ConfigKeys& read, int argc, char** argv) {
  const std::string& field = e.field();
  if (e.file().empty() && !read.file.empty() && field.rfind("--", 0) == 0) {
    const std::string key = field.substr(2);
    if (read.keys.count(key) && !OnCommandLine(field, argc, argv)) {
      throw InputError(read.file, key, e.problem());
    }
  }
  throw;
}

}  // namespace rigcal::cli
