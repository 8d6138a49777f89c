#pragma once
// Strict reading of YAML mappings (yaml-cpp stays out of every other header).
//
// A YamlMap reads the keys it is asked for, checks type, size and range, and at finish() reports
// every key it was not asked for as unknown.  Problems are collected, never thrown one by one, each
// as "file:key.path: message (line N)".
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace hfc {

class ConfigProblems {
 public:
  explicit ConfigProblems(std::string file) : file_(std::move(file)) {}
  /// "file:key: message (line N)", or "FLAG (key): message" when key (or a parent of it) was set on
  /// the command line by FLAG (label()).
  void add(const std::string& key, const std::string& message, int line = -1);
  /// A message already formatted (another file's problems).
  void add_formatted(std::string message) { messages_.push_back(std::move(message)); }
  /// Values at key and below came from the command line, as `flag` (e.g. "--duration").
  void label(const std::string& key, const std::string& flag) { labels_[key] = flag; }
  /// Line numbers are meaningless once files are merged (extends:); then they are left out.
  void omit_lines() { lines_ = false; }
  bool empty() const { return messages_.empty(); }
  const std::vector<std::string>& messages() const { return messages_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> messages_;
  std::map<std::string, std::string> labels_;
  bool lines_ = true;
};

/// Reports every key that is not a plain scalar (a list or a mapping used as a key) and every key
/// that appears twice in one mapping, at any depth.  yaml-cpp accepts both: the first of two
/// duplicates would silently win.  Also refuses trees nested deeper than 64 levels or with more than
/// 2e6 values (an alias that refers to itself, or aliases that multiply): returns false for those, and
/// the tree must not be walked further.
bool check_keys(const YAML::Node& node, const std::string& path, ConfigProblems& problems);

/// Sets the value at `path` ("a.b.c", "uavs[2].mass") in root to the YAML text `value`, creating
/// mappings on the way; reports a path that cannot be followed, as `flag`.  Returns false on error.
bool set_path(YAML::Node& root, const std::string& path, const std::string& value, const std::string& flag,
              ConfigProblems& problems);

/// Deep merge for `extends:`: mappings merge key by key, anything else in `over` replaces `base`.
YAML::Node merge_yaml(const YAML::Node& base, const YAML::Node& over);

/// A check returns an error message, or nothing when the value is fine.
template <typename T>
using Check = std::function<std::optional<std::string>(const T&)>;

Check<double> positive();
Check<double> non_negative();
Check<double> in_range(double lo, double hi);  ///< closed interval
Check<int> int_at_least(int lo);

class YamlMap {
 public:
  /// An absent node is an empty map.  A node that is not a map is reported.
  YamlMap(const YAML::Node& node, std::string path, ConfigProblems& problems);

  bool has(const std::string& key) const;
  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  int line_of(const std::string& key) const;

  /// Reads key into out when present (out keeps its default when absent, unless required).
  void read(const std::string& key, double& out, bool required = false, const Check<double>& check = {});
  void read(const std::string& key, int& out, bool required = false, const Check<int>& check = {});
  void read(const std::string& key, std::int64_t& out, bool required = false);
  void read(const std::string& key, bool& out, bool required = false);
  void read(const std::string& key, std::string& out, bool required = false);
  /// Fixed-size vector: exactly out.size() numbers.
  template <int N>
  void read(const std::string& key, Eigen::Matrix<double, N, 1>& out, bool required = false,
            const Check<double>& each = {}) {
    Eigen::VectorXd v = out;
    if (read_vector(key, v, N, required, each)) out = v;
  }
  /// Square or rectangular matrix as a list of rows; rows = -1 accepts any count.
  bool read_matrix(const std::string& key, Eigen::MatrixXd& out, int rows, int cols, bool required);
  bool read_vector(const std::string& key, Eigen::VectorXd& out, int size, bool required,
                   const Check<double>& each = {});

  /// String that must be one of the names in `choices`.
  template <typename E>
  void read_enum(const std::string& key, E& out, const std::map<std::string, E>& choices, bool required = false) {
    std::string s;
    if (!take(key, required)) return;
    read(key, s);
    auto it = choices.find(s);
    if (it != choices.end()) {
      out = it->second;
      return;
    }
    std::string names;
    for (const auto& [name, value] : choices) names += (names.empty() ? "" : ", ") + name;
    problems_.add(key_path(key), "must be one of " + names + ", got '" + s + "'", line_of(key));
  }

  /// Nested mapping; absent -> empty map (reported when required).
  YamlMap map(const std::string& key, bool required = false);
  /// Sequence of mappings.
  std::vector<YamlMap> list(const std::string& key, bool required = false);

  /// Keys present in the file that nobody read are unknown.
  void finish();

  ConfigProblems& problems() { return problems_; }
  /// A problem with this key (which then counts as read: not also "unknown").
  void report(const std::string& key, const std::string& message) {
    used_.insert(key);
    problems_.add(key_path(key), message, line_of(key));
  }

 private:
  /// Marks `key` read; true when it is present (absent and required: reports "is required").
  bool take(const std::string& key, bool required) {
    used_.insert(key);
    if (has(key)) return true;
    if (required) problems_.add(key_path(key), "is required");
    return false;
  }
  std::optional<double> number(const YAML::Node& n, const std::string& key_for_message);

  YAML::Node node_;
  std::string path_;
  ConfigProblems& problems_;
  std::set<std::string> used_;
  bool valid_map_ = true;
};

}  // namespace hfc
