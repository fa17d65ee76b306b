// The YAML-subset reader: structure, line numbers, and refusals with the line named.
#include <doctest/doctest.h>

#include "firmware_like/io/yaml_lite.hpp"

using taskrec::io::parse_yaml;
using taskrec::io::YamlNode;

namespace {
YamlNode parse_ok(const std::string& text) {
  YamlNode root;
  std::string error;
  const bool ok = parse_yaml(text, "t.yaml", root, error);
  INFO(error);
  REQUIRE(ok);
  return root;
}
std::string parse_error(const std::string& text) {
  YamlNode root;
  std::string error;
  CHECK_FALSE(parse_yaml(text, "t.yaml", root, error));
  return error;
}
}  // namespace

TEST_CASE("yaml: mappings, flow and block sequences, comments, quotes, lines") {
  const YamlNode root = parse_ok(
      "# header comment\n"
      "a: 1   # trailing comment\n"
      "b: \"x # not a comment\"\n"
      "list: [one, 'two words', three]\n"
      "multi: [p, q,\n"
      "        r]\n"
      "nested:\n"
      "  k: v\n"
      "  seq:\n"
      "    - name: first\n"
      "      value: 1\n"
      "    - name: second\n"
      "    - plain\n"
      "same_indent:\n"
      "- x\n"
      "- y\n");
  REQUIRE(root.is_map());
  CHECK(root.find("a")->scalar == "1");
  CHECK(root.find("a")->line == 2);
  CHECK(root.find("b")->scalar == "x # not a comment");
  const YamlNode* list = root.find("list");
  REQUIRE(list->is_sequence());
  REQUIRE(list->items.size() == 3);
  CHECK(list->items[1].scalar == "two words");
  const YamlNode* multi = root.find("multi");
  REQUIRE(multi->items.size() == 3);
  CHECK(multi->items[0].line == 5);
  CHECK(multi->items[2].line == 6);  // an item on the continuation line has that line
  const YamlNode* seq = root.find("nested")->find("seq");
  REQUIRE(seq->items.size() == 3);
  CHECK(seq->items[0].find("name")->scalar == "first");
  CHECK(seq->items[0].find("value")->scalar == "1");
  CHECK(seq->items[0].line == 10);
  CHECK(seq->items[1].find("name")->scalar == "second");
  CHECK(seq->items[2].scalar == "plain");
  CHECK(root.find("same_indent")->items.size() == 2);
  CHECK(root.find("missing") == nullptr);
}

TEST_CASE("yaml: errors name the file and the line") {
  CHECK(parse_error("a: 1\na: 2\n") == "t.yaml:2: duplicate key `a`");
  CHECK(parse_error("a: [x, y\n") == "t.yaml:1: unterminated `[` list");
  CHECK(parse_error("a: 1\n\tb: 2\n") == "t.yaml:2: tab in indentation (use spaces)");
  CHECK(parse_error("a: \"open\n") == "t.yaml:1: unterminated quoted string");
  CHECK(parse_error("a: 1\njust text\n") == "t.yaml:2: expected `key: value`, found `just text`");
  CHECK(parse_error("a:\n  - x\n  b: 1\n") == "t.yaml:3: expected `- item` in this sequence");
  CHECK(parse_error("a: &anchor 1\n") == "t.yaml:1: anchors, aliases and tags are not supported");
  CHECK(parse_error("a: {b: 1}\n") == "t.yaml:1: flow mappings `{...}` are not supported");
  CHECK(parse_error("a: |\n  text\n") == "t.yaml:1: multi-line scalars are not supported");
  CHECK(parse_error("a: 1\n    b: 2\n") == "t.yaml:2: unexpected indentation");
}

TEST_CASE("yaml: a missing file is named") {
  YamlNode root;
  std::string error;
  CHECK_FALSE(taskrec::io::load_yaml_file("/nonexistent/x.yaml", root, error));
  CHECK(error == "/nonexistent/x.yaml: cannot open file: No such file or directory");
}
