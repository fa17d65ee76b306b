#include "firmware_like/io/yaml_lite.hpp"

#include "hal/common/raw_file.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unordered_set>

namespace taskrec::io {

YamlNode::YamlNode() = default;
YamlNode::YamlNode(const YamlNode&) = default;
YamlNode::YamlNode(YamlNode&&) noexcept = default;
YamlNode& YamlNode::operator=(const YamlNode&) = default;
YamlNode& YamlNode::operator=(YamlNode&&) noexcept = default;
YamlNode::~YamlNode() = default;

const YamlNode* YamlNode::find(const std::string& key) const {
  if (kind != Kind::kMap) return nullptr;
  for (const auto& [k, v] : map) {
    if (k == key) return &v;
  }
  return nullptr;
}

namespace {

struct Line {
  int number = 0;
  int indent = 0;
  std::string text;  // without indentation and comment, right-trimmed
};

std::string rtrim(const std::string& s) {
  std::size_t e = s.find_last_not_of(" \t\r");
  return e == std::string::npos ? std::string() : s.substr(0, e + 1);
}
std::string trim(const std::string& s) {
  std::size_t b = s.find_first_not_of(" \t");
  return b == std::string::npos ? std::string() : rtrim(s.substr(b));
}

class Parser {
 public:
  Parser(const std::string& file, std::string& error) : file_(file), error_(error) {}

  bool split(const std::string& text) {
    std::istringstream in(text);
    std::string raw;
    int number = 0;
    while (std::getline(in, raw)) {
      ++number;
      const std::size_t lead = raw.find_first_not_of(" \t");
      if (lead != std::string::npos && raw.substr(0, lead).find('\t') != std::string::npos) {
        return fail(number, "tab in indentation (use spaces)");
      }
      std::string body;
      if (!strip_comment(raw, number, body)) return false;
      body = rtrim(body);
      std::size_t indent = body.find_first_not_of(' ');
      if (indent == std::string::npos) continue;
      lines_.push_back(Line{number, static_cast<int>(indent), body.substr(indent)});
    }
    return true;
  }

  bool parse(YamlNode& root) {
    if (lines_.empty()) {
      root = YamlNode{};
      root.kind = YamlNode::Kind::kMap;
      root.line = 1;
      return true;
    }
    std::size_t pos = 0;
    if (!parse_block(pos, lines_[0].indent, root)) return false;
    if (pos < lines_.size()) return fail(lines_[pos].number, "unexpected indentation");
    return true;
  }

 private:
  bool fail(int line, const std::string& what) {
    error_ = file_ + ":" + std::to_string(line) + ": " + what;
    return false;
  }

  // Removes a `#` comment that is not inside quotes.
  bool strip_comment(const std::string& raw, int number, std::string& out) {
    char quote = 0;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const char c = raw[k];
      if (quote) {
        if (c == quote) quote = 0;
        continue;
      }
      if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#' && (k == 0 || raw[k - 1] == ' ' || raw[k - 1] == '\t')) {
        out = raw.substr(0, k);
        return true;
      }
    }
    if (quote) return fail(number, "unterminated quoted string");
    out = raw;
    return true;
  }

  // The block (mapping or sequence) whose lines start at lines_[pos] with exactly `indent`.
  bool parse_block(std::size_t& pos, int indent, YamlNode& node) {
    const Line& first = lines_[pos];
    node.line = first.number;
    const bool sequence = first.text == "-" || first.text.rfind("- ", 0) == 0;
    node.kind = sequence ? YamlNode::Kind::kSequence : YamlNode::Kind::kMap;
    std::unordered_set<std::string> keys;  // the mapping's keys so far, for the duplicate check
    while (pos < lines_.size() && lines_[pos].indent == indent) {
      const Line& ln = lines_[pos];
      const bool dash = ln.text == "-" || ln.text.rfind("- ", 0) == 0;
      if (dash != sequence) {
        return fail(ln.number, sequence ? "expected `- item` in this sequence" : "expected `key: value` in this mapping");
      }
      if (sequence) {
        YamlNode item;
        if (!parse_sequence_item(pos, indent, item)) return false;
        node.items.push_back(std::move(item));
      } else {
        if (!parse_map_entry(pos, indent, node, keys)) return false;
      }
    }
    if (pos < lines_.size() && lines_[pos].indent > indent) return fail(lines_[pos].number, "unexpected indentation");
    return true;
  }

  bool parse_sequence_item(std::size_t& pos, int indent, YamlNode& item) {
    Line& ln = lines_[pos];
    std::string rest = ln.text == "-" ? std::string() : trim(ln.text.substr(2));
    if (rest.empty()) {  // `-` alone: the item is the indented block below
      ++pos;
      if (pos >= lines_.size() || lines_[pos].indent <= indent) return fail(ln.number, "empty sequence item");
      return parse_block(pos, lines_[pos].indent, item);
    }
    if (looks_like_key(rest)) {
      // `- key: value`: a mapping whose first key sits at the column after "- ".
      const int inner = indent + static_cast<int>(ln.text.size() - rest.size());
      ln.text = rest;
      ln.indent = inner;
      return parse_block(pos, inner, item);
    }
    ++pos;
    return parse_value(rest, ln.number, pos, item);
  }

  bool parse_map_entry(std::size_t& pos, int indent, YamlNode& node, std::unordered_set<std::string>& keys) {
    const Line& ln = lines_[pos];
    const std::size_t colon = key_colon(ln.text);
    if (colon == std::string::npos) return fail(ln.number, "expected `key: value`, found `" + ln.text + "`");
    std::string key = unquote(trim(ln.text.substr(0, colon)));
    if (key.empty()) return fail(ln.number, "empty key");
    if (!keys.insert(key).second) return fail(ln.number, "duplicate key `" + key + "`");
    std::string rest = trim(ln.text.substr(colon + 1));
    const int line = ln.number;
    ++pos;
    YamlNode value;
    if (rest.empty()) {
      if (pos < lines_.size() && lines_[pos].indent > indent) {
        if (!parse_block(pos, lines_[pos].indent, value)) return false;
      } else if (pos < lines_.size() && lines_[pos].indent == indent &&
                 (lines_[pos].text == "-" || lines_[pos].text.rfind("- ", 0) == 0)) {
        if (!parse_block(pos, indent, value)) return false;  // a sequence at the key's own indentation
      } else {
        value.kind = YamlNode::Kind::kScalar;
        value.line = line;
      }
    } else if (!parse_value(rest, line, pos, value)) {
      return false;
    }
    node.map.emplace_back(std::move(key), std::move(value));
    node.key_lines.push_back(line);
    return true;
  }

  // A scalar or a flow sequence (which may continue on the following lines).
  bool parse_value(std::string text, int line, std::size_t& pos, YamlNode& value) {
    value.line = line;
    if (!text.empty() && (text[0] == '&' || text[0] == '*' || text[0] == '!')) {
      return fail(line, "anchors, aliases and tags are not supported");
    }
    if (!text.empty() && text[0] == '{') return fail(line, "flow mappings `{...}` are not supported");
    if (!text.empty() && text[0] == '[') {
      std::vector<std::pair<std::size_t, int>> starts{{0, line}};  // offset in `text` -> file line
      // The list's continuation lines are scanned once each: the bracket depth and the open quote carry
      // over from one line to the next, so a long list costs linear time.
      FlowScan scan;
      scan.feed(text);
      while (!scan.balanced()) {
        if (pos >= lines_.size()) return fail(line, "unterminated `[` list");
        text += " ";
        starts.emplace_back(text.size(), lines_[pos].number);
        text += lines_[pos].text;
        scan.feed(lines_[pos].text);
        ++pos;
      }
      return parse_flow(text, starts, value);
    }
    if (text == "|" || text == ">" || text.rfind("|", 0) == 0 || text.rfind(">", 0) == 0) {
      return fail(line, "multi-line scalars are not supported");
    }
    value.kind = YamlNode::Kind::kScalar;
    if ((text.front() == '"' || text.front() == '\'') && (text.size() < 2 || text.back() != text.front())) {
      return fail(line, "unterminated quoted string");
    }
    value.scalar = unquote(text);
    return true;
  }

  // The bracket depth of a flow list's text so far, outside quotes.
  struct FlowScan {
    int depth = 0;
    char quote = 0;
    void feed(const std::string& t) {
      for (char c : t) {
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '[') {
          ++depth;
        } else if (c == ']') {
          --depth;
        }
      }
    }
    bool balanced() const { return depth == 0; }
  };

  bool parse_flow(const std::string& text, const std::vector<std::pair<std::size_t, int>>& starts,
                  YamlNode& value) {
    const int line = starts.front().second;
    // The file line of an offset: the last continuation that starts at or before it (offsets ascend).
    auto line_at = [&](std::size_t offset) {
      const auto after = std::upper_bound(starts.begin(), starts.end(), offset,
                                          [](std::size_t o, const auto& start) { return o < start.first; });
      return after == starts.begin() ? line : std::prev(after)->second;
    };
    value.kind = YamlNode::Kind::kSequence;
    std::size_t k = 1;
    const std::size_t end = text.rfind(']');
    if (end == std::string::npos || trim(text.substr(end + 1)).size() != 0) {
      return fail(line, "text after the closing `]`");
    }
    std::string item;
    std::size_t item_start = 1;
    char quote = 0;
    auto flush = [&](bool last) {
      std::string t = trim(item);
      const std::size_t lead = item.find_first_not_of(' ');
      const int item_line = line_at(item_start + (lead == std::string::npos ? 0 : lead));
      item.clear();
      if (t.empty()) return last;  // `[]` or a trailing comma
      if (t[0] == '[' || t[0] == '{') return false;
      YamlNode n;
      n.line = item_line;
      n.scalar = unquote(t);
      value.items.push_back(std::move(n));
      return true;
    };
    for (; k < end; ++k) {
      const char c = text[k];
      if (quote) {
        item += c;
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
        item += c;
      } else if (c == ',') {
        if (!flush(false)) return fail(line_at(k), "empty or nested item in a `[...]` list");
        item_start = k + 1;
      } else {
        item += c;
      }
    }
    if (!flush(true)) return fail(line, "nested lists are not supported");
    return true;
  }

  static std::size_t key_colon(const std::string& t) {
    char quote = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const char c = t[k];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == ':' && (k + 1 == t.size() || t[k + 1] == ' ')) {
        return k;
      } else if (c == '[') {
        return std::string::npos;
      }
    }
    return std::string::npos;
  }
  static bool looks_like_key(const std::string& t) { return key_colon(t) != std::string::npos; }

  static std::string unquote(const std::string& t) {
    if (t.size() >= 2 && (t.front() == '"' || t.front() == '\'') && t.back() == t.front()) {
      return t.substr(1, t.size() - 2);
    }
    return t;
  }

  std::string file_;
  std::string& error_;
  std::vector<Line> lines_;
};

}  // namespace

bool parse_yaml(const std::string& text, const std::string& file, YamlNode& root, std::string& error) {
  Parser p(file, error);
  root = YamlNode{};
  return p.split(text) && p.parse(root);
}

bool load_yaml_file(const std::string& path, YamlNode& root, std::string& error) {
  std::string text;
  if (hal::read_whole_file(path, hal::kMaxTextFileBytes, text, error) != hal::HalStatus::kOk) return false;
  return parse_yaml(text, path, root, error);
}

}  // namespace taskrec::io
