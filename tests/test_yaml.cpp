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

TEST_CASE("yaml: a flow list over many lines gives each item its own line, and keys repeat only across maps") {
  // 2,000 continuation lines of three items each: item k sits on line 2 + k / 3 (the list opens on line 1
  // with `[` alone). A quote holding `]` or `,` does not end the list or split an item.
  std::string text = "a: [\n";
  for (int l = 0; l < 2000; ++l) text += "  " + std::to_string(3 * l) + ", '" + std::to_string(3 * l + 1) + "],', " +
                                         std::to_string(3 * l + 2) + ",\n";
  text += "]\nb:\n  x: 1\nc:\n  x: 2\n";
  const YamlNode root = parse_ok(text);
  const YamlNode* a = root.find("a");
  REQUIRE(a->items.size() == 6000);
  bool lines_right = true, scalars_right = true;
  for (std::size_t k = 0; k < a->items.size(); ++k) {
    lines_right = lines_right && a->items[k].line == 2 + static_cast<int>(k / 3);
    const std::string want = k % 3 == 1 ? std::to_string(k) + "]," : std::to_string(k);
    scalars_right = scalars_right && a->items[k].scalar == want;
  }
  CHECK(lines_right);
  CHECK(scalars_right);
  CHECK(root.find("b")->find("x")->scalar == "1");
  CHECK(root.find("c")->find("x")->scalar == "2");
  CHECK(parse_error("b:\n  x: 1\n  y: 2\n  x: 3\n") == "t.yaml:4: duplicate key `x`");
}
