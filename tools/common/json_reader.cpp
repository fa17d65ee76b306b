#include "tools/common/json_reader.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "hal/common/excerpt.hpp"

namespace taskrec::tools {

JsonValue::JsonValue() = default;
JsonValue::JsonValue(const JsonValue&) = default;
JsonValue::JsonValue(JsonValue&&) noexcept = default;
JsonValue& JsonValue::operator=(const JsonValue&) = default;
JsonValue& JsonValue::operator=(JsonValue&&) noexcept = default;
JsonValue::~JsonValue() = default;

const JsonValue* JsonValue::find(const std::string& key) const {
  for (const auto& [k, v] : object) {
    if (k == key) return &v;
  }
  return nullptr;
}

const JsonValue& JsonValue::at(const std::string& key) const {
  const JsonValue* v = find(key);
  if (!v) throw JsonError("missing field `" + hal::excerpt(key) + "`");
  return *v;
}

namespace {

class Reader {
 public:
  explicit Reader(const std::string& t) : t_(t) {}

  JsonValue document() {
    JsonValue v = value(0);
    space();
    if (p_ != t_.size()) fail("text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw JsonError("column " + std::to_string(p_ + 1) + ": " + what);
  }
  void space() {
    while (p_ < t_.size() && (t_[p_] == ' ' || t_[p_] == '\t' || t_[p_] == '\n' || t_[p_] == '\r')) ++p_;
  }
  bool eat(char c) {
    space();
    if (p_ < t_.size() && t_[p_] == c) {
      ++p_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(std::string("expected `") + c + "`");
  }
  JsonValue value(int depth) {
    if (depth > 64) fail("nesting deeper than 64");
    space();
    if (p_ >= t_.size()) fail("unexpected end of text");
    JsonValue v;
    const char c = t_[p_];
    if (c == '{') {
      ++p_;
      v.kind = JsonValue::Kind::kObject;
      if (eat('}')) return v;
      do {
        space();
        if (p_ >= t_.size() || t_[p_] != '"') fail("expected a string key");
        std::string k = str();
        for (const auto& kv : v.object) {
          if (kv.first == k) fail("duplicate key `" + hal::excerpt(k) + "`");
        }
        expect(':');
        v.object.emplace_back(std::move(k), value(depth + 1));
      } while (eat(','));
      expect('}');
    } else if (c == '[') {
      ++p_;
      v.kind = JsonValue::Kind::kArray;
      if (eat(']')) return v;
      do {
        v.array.push_back(value(depth + 1));
      } while (eat(','));
      expect(']');
    } else if (c == '"') {
      v.kind = JsonValue::Kind::kString;
      v.string = str();
    } else if (t_.compare(p_, 4, "true") == 0) {
      p_ += 4;
      v.kind = JsonValue::Kind::kBool;
      v.boolean = true;
    } else if (t_.compare(p_, 5, "false") == 0) {
      p_ += 5;
      v.kind = JsonValue::Kind::kBool;
    } else if (t_.compare(p_, 4, "null") == 0) {
      p_ += 4;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      v.number = number();
      v.kind = JsonValue::Kind::kNumber;
    } else {
      fail("unexpected `" + hal::excerpt(t_.substr(p_, 1)) + "`");
    }
    return v;
  }
  // A number by JSON's grammar, -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?, that a double holds.
  double number() {
    const std::size_t begin = p_;
    const auto digits = [&] {
      const std::size_t from = p_;
      while (p_ < t_.size() && t_[p_] >= '0' && t_[p_] <= '9') ++p_;
      return p_ > from;
    };
    if (t_[p_] == '-') ++p_;
    if (p_ < t_.size() && t_[p_] == '0') {
      ++p_;
    } else if (!digits()) {
      fail("bad number: a digit must follow `-`");
    }
    if (p_ < t_.size() && t_[p_] == '.') {
      ++p_;
      if (!digits()) fail("bad number: a digit must follow `.`");
    }
    if (p_ < t_.size() && (t_[p_] == 'e' || t_[p_] == 'E')) {
      ++p_;
      if (p_ < t_.size() && (t_[p_] == '+' || t_[p_] == '-')) ++p_;
      if (!digits()) fail("bad number: a digit must follow the exponent");
    }
    if (p_ < t_.size() && t_[p_] == '\0') fail("a NUL byte inside a number");
    if (p_ < t_.size() && ((t_[p_] >= 'a' && t_[p_] <= 'z') || (t_[p_] >= 'A' && t_[p_] <= 'Z') || t_[p_] == '.'))
      fail("bad number: `" + hal::excerpt(t_.substr(begin, p_ + 1 - begin)) + "`");
    const std::string text = t_.substr(begin, p_ - begin);
    const double x = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(x)) fail("number `" + hal::excerpt(text) + "` is beyond the range of a double");
    return x;
  }
  std::string str() {
    ++p_;  // opening quote
    std::string out;
    while (true) {
      if (p_ >= t_.size()) fail("unterminated string");
      const char c = t_[p_++];
      if (c == '"') return out;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (p_ >= t_.size()) fail("unterminated string");
      const char e = t_[p_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (p_ + 4 > t_.size()) fail("bad \\u escape");
          for (std::size_t k = 0; k < 4; ++k) {
            if (!std::isxdigit(static_cast<unsigned char>(t_[p_ + k]))) fail("bad \\u escape: four hex digits expected");
          }
          const unsigned code = static_cast<unsigned>(std::strtoul(t_.substr(p_, 4).c_str(), nullptr, 16));
          p_ += 4;
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default: fail("bad escape");
      }
    }
  }

  const std::string& t_;
  std::size_t p_ = 0;
};

}  // namespace

JsonValue parse_json(const std::string& text) { return Reader(text).document(); }

}  // namespace taskrec::tools
