// docs/configuration.md against config/default.yaml: the page's listing of the defaults is the
// same YAML document (comments aside), key by key and value by value, and every default written
// in the page's key tables equals the file's value for that key.

#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#ifndef LOADCOMP_SOURCE_DIR
#error "LOADCOMP_SOURCE_DIR must name the source tree"
#endif

namespace {

std::string slurp(const std::string& relative) {
  std::ifstream f(std::string(LOADCOMP_SOURCE_DIR) + "/" + relative);
  EXPECT_TRUE(f.good()) << relative;
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The contents of the page's first ```yaml block.
std::string first_yaml_block(const std::string& markdown) {
  const std::string open = "```yaml\n";
  const std::size_t begin = markdown.find(open);
  if (begin == std::string::npos) return "";
  const std::size_t end = markdown.find("\n```", begin + open.size());
  return markdown.substr(begin + open.size(), end - begin - open.size());
}

/// Two scalars are equal as numbers when both read as doubles (1.0e-6 = 1e-6, .inf = .inf),
/// otherwise as text.
bool same_scalar(const YAML::Node& a, const YAML::Node& b) {
  double x = 0.0, y = 0.0;
  if (YAML::convert<double>::decode(a, x) && YAML::convert<double>::decode(b, y))
    return x == y || (std::isnan(x) && std::isnan(y));
  return a.Scalar() == b.Scalar();
}

/// Compares two YAML trees, reporting each difference with its dotted key.
void expect_same_tree(const YAML::Node& listing, const YAML::Node& file, const std::string& key) {
  const std::string prefix = key.empty() ? "" : key + ".";
  ASSERT_EQ(listing.Type(), file.Type()) << key << ": different kinds of node";
  switch (file.Type()) {
    case YAML::NodeType::Map: {
      std::set<std::string> keys;
      for (const auto& kv : file) keys.insert(kv.first.as<std::string>());
      for (const auto& kv : listing) {
        const std::string k = kv.first.as<std::string>();
        EXPECT_TRUE(keys.count(k)) << prefix + k << ": listed but not in config/default.yaml";
      }
      for (const std::string& k : keys) {
        const std::string dotted = prefix + k;
        if (!listing[k]) {
          ADD_FAILURE() << dotted << ": in config/default.yaml but not listed";
          continue;
        }
        expect_same_tree(listing[k], file[k], dotted);
      }
      break;
    }
    case YAML::NodeType::Sequence:
      ASSERT_EQ(listing.size(), file.size()) << key;
      for (std::size_t i = 0; i < file.size(); ++i)
        expect_same_tree(listing[i], file[i], key + "[" + std::to_string(i) + "]");
      break;
    case YAML::NodeType::Scalar:
      EXPECT_TRUE(same_scalar(listing, file))
          << key << ": listed " << listing.Scalar() << ", config/default.yaml " << file.Scalar();
      break;
    default:
      break;
  }
}

TEST(ConfigurationDocs, ListingOfTheDefaultsEqualsDefaultYaml) {
  const std::string listing = first_yaml_block(slurp("docs/configuration.md"));
  ASSERT_FALSE(listing.empty());
  expect_same_tree(YAML::Load(listing), YAML::Load(slurp("config/default.yaml")), "");
}

/// The node at a dotted key ("contact.offset.window"), or an invalid node.
YAML::Node at(YAML::Node node, const std::string& dotted) {
  std::stringstream s(dotted);
  std::string part;
  while (std::getline(s, part, '.')) {
    if (!node.IsMap() || !node[part]) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(node[part]);  // rebinds (operator= would assign into the tree)
  }
  return node;
}

// Rows `| `key` | … | `default` | …` under a heading that names the section (`### `contact``,
// `#### `differentiator.linear``, `### Top level`): a default cell that starts with a code span
// is a YAML value (`0.5`, `[0, 0, -9.81]`); cells in words ("zeros", "all `true`") are skipped,
// and so are the sections config/default.yaml does not hold.
TEST(ConfigurationDocs, DefaultsInTheKeyTablesEqualDefaultYaml) {
  const YAML::Node file = YAML::Load(slurp("config/default.yaml"));
  std::istringstream page(slurp("docs/configuration.md"));
  const std::regex heading(R"(^#{3,4} (?:`([a-z_.]+)`|Top level)\s*$)");
  std::string line, section;
  bool in_keys = false;
  int default_column = -1, compared = 0;
  while (std::getline(page, line)) {
    std::smatch m;
    if (std::regex_match(line, m, heading)) {
      section = m[1].matched ? m[1].str() + "." : "";
      // A section without defaults (drivers: the cell's hardware) is not in the file; its
      // tables document the code's defaults of each robot and sensor type.
      in_keys = section.empty() || at(file, section.substr(0, section.find('.'))).IsDefined();
      default_column = -1;
      continue;
    }
    if (line.rfind("## ", 0) == 0) in_keys = false;  // Errors, Adding a section
    if (!in_keys || line.rfind("| ", 0) != 0) continue;
    // Cells split at '|', except an escaped "\|" (a choice inside a cell).
    std::vector<std::string> cells;
    std::string text;
    const auto end_cell = [&] {
      const std::size_t a = text.find_first_not_of(' '), b = text.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : text.substr(a, b - a + 1));
      text.clear();
    };
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
        text += '|';
        ++i;
      } else if (line[i] == '|') {
        end_cell();
      } else {
        text += line[i];
      }
    }
    if (text.find_first_not_of(' ') != std::string::npos) end_cell();
    if (cells.empty()) continue;
    if (cells[0] == "key") {
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == "default") default_column = static_cast<int>(i);
      continue;
    }
    if (default_column < 0 || cells[0].size() < 3 || cells[0].front() != '`') continue;
    const std::string key = section + cells[0].substr(1, cells[0].find('`', 1) - 1);
    const std::string& cell = cells[static_cast<std::size_t>(default_column)];
    if (cell.empty() || cell.front() != '`') continue;
    const std::string value = cell.substr(1, cell.find('`', 1) - 1);
    SCOPED_TRACE(key + " = " + value);
    const YAML::Node expected = at(file, key);
    ASSERT_TRUE(expected.IsDefined()) << key << ": documented but not in config/default.yaml";
    expect_same_tree(YAML::Load(value), expected, key);
    ++compared;
  }
  EXPECT_GE(compared, 40);  // the rows with a default written as a value, at this writing
}

}  // namespace
