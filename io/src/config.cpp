#include "loadcomp/io/config.hpp"

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace loadcomp::io {
namespace {

/// What a number read from the file must satisfy besides being finite.
enum class Bound { kAny, kNonNegative, kPositive };

/// |‖q‖ − 1| above this rejects a rotation; below it the rotation is normalised.
constexpr double kUnitQuaternionTolerance = 1e-6;

/// "source:line" with the 1-based line of mark, or "source" alone when the mark is unknown.
std::string location(const std::string& source, const YAML::Mark& mark) {
  return mark.is_null() ? source : source + ":" + std::to_string(mark.line + 1);
}

/// How a node reads in an error message: "'abc'", "a map", …
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

/// One YAML map being read. Each typed read consumes a key (absent keys leave the value alone);
/// finish() rejects every key that nothing read. Each error throws std::invalid_argument
/// "source:line: dotted.key: what", at the line of the key (of the element, inside a sequence).
///
/// A block's section reads in a few lines:
///   root.section("linear", [&](Section& s) { s.read("velocity_std", v, Bound::kPositive); });
class Section {
 public:
  /// node is a map, or null (an empty document, or `key:` with nothing after) for an empty one.
  Section(const YAML::Node& node, std::string path, std::string source)
      : path_(std::move(path)), source_(std::move(source)) {
    for (const auto& key_value : node) {
      const YAML::Node key = key_value.first;
      if (!key.IsScalar()) fail_at(key, path_, "keys must be names, got " + describe(key));
      if (const Entry* first = lookup(key.Scalar()))
        fail_at(key, dotted(key.Scalar()),
                "duplicate key (first at line " + std::to_string(first->key.Mark().line + 1) + ")");
      entries_.push_back({key.Scalar(), key, key_value.second, false});
    }
  }

  /// Reads a number if the key is present; returns whether it was.
  bool read(std::string_view key, double& value, Bound bound) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    value = number(entry->value, entry->key, dotted(key), bound);
    return true;
  }

  /// Reads a sequence of exactly N numbers if the key is present; returns whether it was.
  template <int N>
  bool read(std::string_view key, Eigen::Matrix<double, N, 1>& value, Bound bound) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    const std::string name = dotted(key);
    if (!entry->value.IsSequence())
      fail_at(entry->key, name, "expected a sequence of " + std::to_string(N) + " numbers, got " +
                                    describe(entry->value));
    if (entry->value.size() != static_cast<std::size_t>(N))
      fail_at(entry->key, name, "expected " + std::to_string(N) + " values, got " +
                                    std::to_string(entry->value.size()));
    for (int i = 0; i < N; ++i) {
      const YAML::Node element = entry->value[static_cast<std::size_t>(i)];
      value(i) = number(element, element.IsNull() ? entry->key : element,
                        name + "[" + std::to_string(i) + "]", bound);
    }
    return true;
  }

  /// Reads the nested map under key, if present, with read_body(Section&), then rejects the
  /// nested keys read_body did not read.
  template <typename ReadBody>
  void section(std::string_view key, ReadBody&& read_body) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return;
    if (!entry->value.IsMap() && !entry->value.IsNull())
      fail_at(entry->key, dotted(key), "expected a map, got " + describe(entry->value));
    Section nested(entry->value, dotted(key), source_);
    read_body(nested);
    nested.finish();
  }

  /// Throws for the first key that nothing read, listing the keys this section knows.
  void finish() const {
    for (const Entry& entry : entries_) {
      if (entry.consumed) continue;
      std::string known;
      for (const std::string& name : known_) known += (known.empty() ? "" : ", ") + name;
      fail_at(entry.key, dotted(entry.name), "unknown key (expected one of: " + known + ")");
    }
  }

  /// Throws "source:line: dotted.key: what" at the line of key, which a read found present.
  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    fail_at(lookup(key)->key, dotted(key), what);
  }

 private:
  struct Entry {
    std::string name;
    YAML::Node key;
    YAML::Node value;
    bool consumed;
  };

  const Entry* lookup(std::string_view key) const {
    for (const Entry& entry : entries_)
      if (entry.name == key) return &entry;
    return nullptr;
  }

  /// Records key as known to this section and marks it read; nullptr when absent.
  const Entry* consume(std::string_view key) {
    known_.emplace_back(key);
    for (Entry& entry : entries_) {
      if (entry.name != key) continue;
      entry.consumed = true;
      return &entry;
    }
    return nullptr;
  }

  std::string dotted(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  /// Decodes a finite number within bound; errors are reported at the line of at.
  double number(const YAML::Node& node, const YAML::Node& at, const std::string& name,
                Bound bound) const {
    double value = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value))
      fail_at(at, name, "expected a number, got " + describe(node));
    if (!std::isfinite(value)) fail_at(at, name, "must be finite, got " + node.Scalar());
    if (bound == Bound::kNonNegative && value < 0.0)
      fail_at(at, name, "must be non-negative, got " + node.Scalar());
    if (bound == Bound::kPositive && value <= 0.0)
      fail_at(at, name, "must be positive, got " + node.Scalar());
    return value;
  }

  [[noreturn]] void fail_at(const YAML::Node& at, const std::string& name,
                            const std::string& what) const {
    throw std::invalid_argument(location(source_, at.Mark()) + ": " +
                                (name.empty() ? "" : name + ": ") + what);
  }

  std::string path_;    ///< dotted path of this map, empty at the top level
  std::string source_;  ///< file name for the messages
  std::vector<Entry> entries_;
  std::vector<std::string> known_;
};

void read_flange_to_sensor(Section& section, Pose& flange_to_sensor) {
  section.read("translation", flange_to_sensor.p, Bound::kAny);
  const Eigen::Quaterniond& q = flange_to_sensor.q;
  Eigen::Vector4d wxyz(q.w(), q.x(), q.y(), q.z());
  if (section.read("rotation", wxyz, Bound::kAny)) {
    const double norm = wxyz.norm();
    if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
      std::ostringstream what;
      what << "must be a unit quaternion (w, x, y, z), its norm is " << norm;
      section.fail("rotation", what.str());
    }
    flange_to_sensor.q = Eigen::Quaterniond(wxyz(0), wxyz(1), wxyz(2), wxyz(3)).normalized();
  }
}

void read_differentiator(Section& section, estimation::PoseDifferentiatorParams& params) {
  section.read("max_dt", params.max_dt, Bound::kPositive);
  section.read("quaternion_norm_tolerance", params.quaternion_norm_tolerance, Bound::kPositive);
  section.section("linear", [&p = params.linear](Section& linear) {
    linear.read("process_noise", p.process_noise, Bound::kNonNegative);
    linear.read("measurement_noise", p.measurement_noise, Bound::kPositive);
    linear.read("initial_velocity_std", p.initial_velocity_std, Bound::kPositive);
    linear.read("initial_acceleration_std", p.initial_acceleration_std, Bound::kPositive);
  });
  section.section("angular", [&p = params.angular](Section& angular) {
    angular.read("process_noise", p.process_noise, Bound::kNonNegative);
    angular.read("measurement_noise", p.measurement_noise, Bound::kPositive);
    angular.read("initial_omega_std", p.initial_omega_std, Bound::kPositive);
    angular.read("initial_domega_std", p.initial_domega_std, Bound::kPositive);
  });
}

void read_config(Section& root, Config& config) {
  root.read("rate", config.rate, Bound::kPositive);
  root.read("gravity", config.gravity_base, Bound::kAny);
  root.section("flange_to_sensor", [&config](Section& section) {
    read_flange_to_sensor(section, config.differentiator.flange_to_sensor);
  });
  root.section("differentiator", [&config](Section& section) {
    read_differentiator(section, config.differentiator);
  });
  config.differentiator.nominal_dt = 1.0 / config.rate;
}

}  // namespace

Config parse_config(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node document;
  try {
    document = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(location(source_name, e.mark) + ": YAML syntax error: " + e.msg);
  }
  if (!document.IsMap() && !document.IsNull())
    throw std::invalid_argument(location(source_name, document.Mark()) +
                                ": expected a map of keys at the top level, got " +
                                describe(document));
  Config config;
  Section root(document, "", source_name);
  read_config(root, config);
  root.finish();
  try {
    config.differentiator.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source_name + ": differentiator." + e.what());
  }
  return config;
}

Config load_config(const std::string& path) {
  std::error_code error;
  std::ifstream file(path);
  if (!std::filesystem::is_regular_file(path, error) || !file)
    throw std::invalid_argument(path + ": cannot read the configuration file");
  const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  return parse_config(text, path);
}

}  // namespace loadcomp::io
