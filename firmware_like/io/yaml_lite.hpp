#pragma once
// A small reader for the YAML subset taskrec's configuration uses, with the line of every node so that
// errors can name it. Start-up code only: it allocates, and reports errors as values (no exceptions).
//
// Supported: `# comments`; block mappings `key: value` / `key:` + an indented block; block sequences
// `- item` (an item may start a mapping: `- name: x` with its other keys aligned below); flow sequences
// `[a, b, "c d"]`, which may span lines; plain, 'single' and "double" quoted scalars.
// Not supported (refused with a message): anchors, aliases, tags, multi-line scalars, flow mappings.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace taskrec::io {

struct YamlNode {
  // Declared here and defaulted in yaml_lite.cpp, where YamlNode is complete: `map` holds pairs with a
  // YamlNode inside, which clang's libstdc++ checks refuse to instantiate while the class is incomplete.
  YamlNode();
  YamlNode(const YamlNode&);
  YamlNode(YamlNode&&) noexcept;
  YamlNode& operator=(const YamlNode&);
  YamlNode& operator=(YamlNode&&) noexcept;
  ~YamlNode();

  enum class Kind { kScalar, kMap, kSequence };
  Kind kind = Kind::kScalar;
  int line = 0;                                      // 1-based line where the node starts
  std::string scalar;                                // kScalar
  std::vector<std::pair<std::string, YamlNode>> map;  // kMap, in file order
  std::vector<int> key_lines;                        // kMap: the line of each key
  std::vector<YamlNode> items;                       // kSequence

  bool is_scalar() const { return kind == Kind::kScalar; }
  bool is_map() const { return kind == Kind::kMap; }
  bool is_sequence() const { return kind == Kind::kSequence; }
  // The value of `key` in a mapping, or nullptr.
  const YamlNode* find(const std::string& key) const;
};

// Parses `text`; on failure returns false and sets `error` to "<file>:<line>: <what>".
bool parse_yaml(const std::string& text, const std::string& file, YamlNode& root, std::string& error);
// Reads and parses a file; a missing or unreadable file is an error naming it.
bool load_yaml_file(const std::string& path, YamlNode& root, std::string& error);

}  // namespace taskrec::io
