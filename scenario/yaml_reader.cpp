#include "scenario/yaml_reader.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

namespace hfc {

void ConfigProblems::add(const std::string& key, const std::string& message, int line) {
  for (const auto& [path, flag] : labels_) {
    if (key == path || key.starts_with(path + ".") || key.starts_with(path + "[")) {
      messages_.push_back(flag + " (" + key + "): " + message);
      return;
    }
  }
  std::string m = file_ + ":" + key + ": " + message;
  if (line >= 0 && lines_) m += " (line " + std::to_string(line + 1) + ")";
  messages_.push_back(std::move(m));
}

namespace {
std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string kind_of(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "not a plain name";
}

}  // namespace

namespace {

// Deeper than any scenario needs; also where an alias that refers to its own anchor ends.
constexpr int kMaxDepth = 64;
// Aliases can make a small file a huge tree ("billion laughs"): stop counting there.
constexpr long kMaxNodes = 2'000'000;

struct KeyWalk {
  ConfigProblems& problems;
  long nodes = 0;
  bool stopped = false;

  void walk(const YAML::Node& node, const std::string& path, int depth) {
    if (stopped) return;
    if (++nodes > kMaxNodes) {
      problems.add(path.empty() ? "(top level)" : path,
                   "the file expands to more than " + std::to_string(kMaxNodes) + " values (aliases?)");
      stopped = true;
      return;
    }
    if (depth > kMaxDepth) {
      problems.add(path, "nested deeper than " + std::to_string(kMaxDepth) + " levels (an alias to itself?)",
                   node.Mark().line);
      stopped = true;
      return;
    }
    if (node.IsSequence()) {
      for (size_t i = 0; i < node.size() && !stopped; ++i)
        walk(node[i], path + "[" + std::to_string(i) + "]", depth + 1);
      return;
    }
    if (!node.IsMap()) return;
    std::map<std::string, int> seen;  // key -> line
    for (const auto& kv : node) {
      if (stopped) return;
      if (!kv.first.IsScalar()) {
        problems.add(path.empty() ? "(top level)" : path, "a key must be a plain name, got " + kind_of(kv.first),
                     kv.first.Mark().line);
        continue;
      }
      const std::string key = kv.first.Scalar();
      const std::string key_path = path.empty() ? key : path + "." + key;
      const auto [it, fresh] = seen.emplace(key, kv.first.Mark().line);
      if (!fresh)
        problems.add(key_path, "duplicate key (first on line " + std::to_string(it->second + 1) + ")",
                     kv.first.Mark().line);
      walk(kv.second, key_path, depth + 1);
    }
  }
};

}  // namespace

bool check_keys(const YAML::Node& node, const std::string& path, ConfigProblems& problems) {
  KeyWalk w{problems};
  w.walk(node, path, 0);
  return !w.stopped;
}

YAML::Node merge_yaml(const YAML::Node& base, const YAML::Node& over) {
  if (!base || !base.IsMap() || !over || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    if (!kv.first.IsScalar()) continue;  // reported by check_keys
    const std::string key = kv.first.Scalar();
    out[key] = merge_yaml(base[key], kv.second);
  }
  return out;
}

bool set_path(YAML::Node& root, const std::string& path, const std::string& value, const std::string& flag,
              ConfigProblems& problems) {
  auto fail = [&](const std::string& why) {
    problems.add_formatted(flag + ": " + why);
    return false;
  };
  if (path.empty()) return fail("needs a key, as key.path=value");
  bool blank = true;
  for (char c : value) blank = blank && std::isspace(static_cast<unsigned char>(c));
  if (blank) return fail("needs a value after '='");
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    return fail("the value '" + value + "' is not valid YAML: " + e.msg);
  }
  // Split "a.b[2].c" into segments: names and indices.
  std::vector<std::pair<std::string, long>> segments;  // (name, -1) or ("", index)
  std::string name;
  for (size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      if (name.empty() && (segments.empty() || segments.back().second < 0)) return fail("'" + path + "' has an empty key");
      if (!name.empty()) segments.emplace_back(name, -1);
      name.clear();
    } else if (c == '[') {
      if (!name.empty()) segments.emplace_back(name, -1);
      name.clear();
      const size_t close = path.find(']', i);
      if (close == std::string::npos) return fail("'" + path + "': '[' without ']'");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
        return fail("'" + path + "': [" + digits + "] is not a list index");
      segments.emplace_back("", std::stol(digits));
      i = close;
    } else {
      name += c;
    }
  }
  if (!name.empty()) segments.emplace_back(name, -1);
  if (segments.empty()) return fail("needs a key, as key.path=value");
  // Walk with raw node handles; yaml-cpp nodes are references into one tree.
  YAML::Node node = root;
  std::string so_far;
  for (size_t s = 0; s < segments.size(); ++s) {
    const auto& [key, index] = segments[s];
    const bool last = s + 1 == segments.size();
    if (index < 0) {
      if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
      if (!node.IsMap()) return fail("'" + (so_far.empty() ? std::string("(top level)") : so_far) + "' is not a mapping");
      so_far += (so_far.empty() ? "" : ".") + key;
      if (last) {
        node[key] = parsed;
        return true;
      }
      YAML::Node child = node[key];
      if (!child || child.IsNull()) {
        node[key] = YAML::Node(YAML::NodeType::Map);
        child = node[key];
      }
      node.reset(child);
    } else {
      if (!node.IsSequence()) return fail("'" + so_far + "' is not a list");
      if (static_cast<size_t>(index) >= node.size())
        return fail("'" + so_far + "' has " + std::to_string(node.size()) + " entries, no [" + std::to_string(index) + "]");
      so_far += "[" + std::to_string(index) + "]";
      if (last) {
        node[static_cast<size_t>(index)] = parsed;
        return true;
      }
      YAML::Node child = node[static_cast<size_t>(index)];
      node.reset(child);
    }
  }
  return true;
}

Check<double> positive() {
  return [](const double& v) -> std::optional<std::string> {
    if (v > 0.0) return std::nullopt;
    return "must be > 0, got " + fmt(v);
  };
}
Check<double> non_negative() {
  return [](const double& v) -> std::optional<std::string> {
    if (v >= 0.0) return std::nullopt;
    return "must be >= 0, got " + fmt(v);
  };
}
Check<double> in_range(double lo, double hi) {
  return [lo, hi](const double& v) -> std::optional<std::string> {
    if (v >= lo && v <= hi) return std::nullopt;
    return "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v);
  };
}
Check<int> int_at_least(int lo) {
  return [lo](const int& v) -> std::optional<std::string> {
    if (v >= lo) return std::nullopt;
    return "must be >= " + std::to_string(lo) + ", got " + std::to_string(v);
  };
}

YamlMap::YamlMap(const YAML::Node& node, std::string path, ConfigProblems& problems)
    : node_(node), path_(std::move(path)), problems_(problems) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    problems_.add(path_.empty() ? "(top level)" : path_, "must be a mapping of keys to values",
                  node_.Mark().line);
    valid_map_ = false;
  }
}

bool YamlMap::has(const std::string& key) const {
  return valid_map_ && node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

int YamlMap::line_of(const std::string& key) const {
  if (!has(key)) return node_ ? node_.Mark().line : -1;
  return node_[key].Mark().line;
}

std::optional<double> YamlMap::number(const YAML::Node& n, const std::string& key_for_message) {
  if (!n.IsScalar()) {
    problems_.add(key_for_message, "must be a number", n.Mark().line);
    return std::nullopt;
  }
  double v = 0.0;
  if (!YAML::convert<double>::decode(n, v)) {
    problems_.add(key_for_message, "must be a number, got '" + n.Scalar() + "'", n.Mark().line);
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    problems_.add(key_for_message, "must be finite, got '" + n.Scalar() + "'", n.Mark().line);
    return std::nullopt;
  }
  return v;
}

void YamlMap::read(const std::string& key, double& out, bool required, const Check<double>& check) {
  if (!take(key, required)) return;
  const auto v = number(node_[key], key_path(key));
  if (!v) return;
  if (check) {
    if (auto err = check(*v)) {
      report(key, *err);
      return;
    }
  }
  out = *v;
}

void YamlMap::read(const std::string& key, int& out, bool required, const Check<int>& check) {
  std::int64_t v = out;
  const size_t before = problems_.messages().size();
  read(key, v, required);
  if (problems_.messages().size() != before || !has(key)) return;
  if (v < -2147483647LL || v > 2147483647LL) {
    report(key, "is out of range for an integer");
    return;
  }
  const int iv = static_cast<int>(v);
  if (check) {
    if (auto err = check(iv)) {
      report(key, *err);
      return;
    }
  }
  out = iv;
}

void YamlMap::read(const std::string& key, std::int64_t& out, bool required) {
  if (!take(key, required)) return;
  const YAML::Node n = node_[key];
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
    report(key, "must be an integer, got '" + (n.IsScalar() ? n.Scalar() : std::string("a non-scalar")) + "'");
    return;
  }
  out = v;
}

void YamlMap::read(const std::string& key, bool& out, bool required) {
  if (!take(key, required)) return;
  const YAML::Node n = node_[key];
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    report(key, "must be true or false");
    return;
  }
  out = v;
}

void YamlMap::read(const std::string& key, std::string& out, bool required) {
  if (!take(key, required)) return;
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) {
    report(key, "must be a string");
    return;
  }
  out = n.Scalar();
}

bool YamlMap::read_vector(const std::string& key, Eigen::VectorXd& out, int size, bool required,
                          const Check<double>& each) {
  if (!take(key, required)) return false;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) {
    report(key, "must be a list of numbers");
    return false;
  }
  if (size >= 0 && static_cast<int>(n.size()) != size) {
    report(key, "must have " + std::to_string(size) + " entries, got " + std::to_string(n.size()));
    return false;
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
  bool ok = true;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string where = key_path(key) + "[" + std::to_string(i) + "]";
    const auto x = number(n[i], where);
    if (!x) {
      ok = false;
      continue;
    }
    if (each) {
      if (auto err = each(*x)) {
        problems_.add(where, *err, n[i].Mark().line);
        ok = false;
        continue;
      }
    }
    v(static_cast<Eigen::Index>(i)) = *x;
  }
  if (ok) out = v;
  return ok;
}

bool YamlMap::read_matrix(const std::string& key, Eigen::MatrixXd& out, int rows, int cols, bool required) {
  if (!take(key, required)) return false;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) {
    report(key, "must be a list of rows");
    return false;
  }
  if (rows >= 0 && static_cast<int>(n.size()) != rows) {
    report(key, "must have " + std::to_string(rows) + " rows, got " + std::to_string(n.size()));
    return false;
  }
  const int r = static_cast<int>(n.size());
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(r, cols < 0 ? r : cols);
  bool ok = true;
  for (int i = 0; i < r; ++i) {
    const YAML::Node row = n[static_cast<size_t>(i)];
    const std::string where = key_path(key) + "[" + std::to_string(i) + "]";
    if (!row.IsSequence() || static_cast<int>(row.size()) != m.cols()) {
      problems_.add(where, "must be a list of " + std::to_string(m.cols()) + " numbers", row.Mark().line);
      ok = false;
      continue;
    }
    for (int j = 0; j < m.cols(); ++j) {
      const auto x = number(row[static_cast<size_t>(j)], where + "[" + std::to_string(j) + "]");
      if (!x) {
        ok = false;
        continue;
      }
      m(i, j) = *x;
    }
  }
  if (ok) out = m;
  return ok;
}

YamlMap YamlMap::map(const std::string& key, bool required) {
  if (!take(key, required)) return YamlMap(YAML::Node(), key_path(key), problems_);
  return YamlMap(node_[key], key_path(key), problems_);
}

std::vector<YamlMap> YamlMap::list(const std::string& key, bool required) {
  std::vector<YamlMap> out;
  if (!take(key, required)) return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) {
    report(key, "must be a list");
    return out;
  }
  for (size_t i = 0; i < n.size(); ++i) out.emplace_back(n[i], key_path(key) + "[" + std::to_string(i) + "]", problems_);
  return out;
}

void YamlMap::finish() {
  if (!valid_map_ || !node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) continue;  // reported by check_keys
    const std::string k = kv.first.Scalar();
    if (!used_.count(k)) problems_.add(key_path(k), "unknown key", kv.first.Mark().line);
  }
}

}  // namespace hfc
