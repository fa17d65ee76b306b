// The fixed-buffer JSON writer and the tools' JSON reader, against each other and against hand-written text.
#include <doctest/doctest.h>

#include <cmath>

#include "firmware_like/events/json_writer.hpp"
#include "tools/common/json_reader.hpp"

using taskrec::events::JsonWriter;
using taskrec::tools::parse_json;

TEST_CASE("json writer: exact text, commas, escapes, non-finite numbers") {
  char buf[256];
  JsonWriter w(buf, sizeof buf);
  w.begin_object();
  w.key("a");
  w.integer(3);
  w.key("b");
  w.begin_array();
  w.number(0.5);
  w.number(1e-12);
  w.boolean(true);
  w.null();
  w.end_array();
  w.key("s");
  w.string("q\"\\\n");
  w.key("nan");
  w.number(std::nan(""));
  w.key("negzero");
  w.number(-0.0);
  w.end_object();
  CHECK(w.view() == R"({"a":3,"b":[0.5,1e-12,true,null],"s":"q\"\\\u000a","nan":null,"negzero":0})");
  CHECK_FALSE(w.overflowed());
  const auto v = parse_json(std::string(w.view()));
  CHECK(v.at("s").string == "q\"\\\n");
  CHECK(v.at("b").array[1].number == doctest::Approx(1e-12));
}

TEST_CASE("json writer: overflow is flagged, never overrun") {
  char buf[8];
  JsonWriter w(buf, sizeof buf);
  w.begin_object();
  w.key("long key");
  w.string("long value");
  w.end_object();
  CHECK(w.overflowed());
  CHECK(w.view().size() < sizeof buf);
}

TEST_CASE("json reader: errors say the column") {
  using taskrec::tools::JsonError;
  CHECK_THROWS_WITH_AS(parse_json(R"({"a":1,})"), "column 8: expected a string key", JsonError);
  CHECK_THROWS_WITH_AS(parse_json(R"({"a":1} x)"), "column 9: text after the JSON value", JsonError);
  CHECK_THROWS_WITH_AS(parse_json(R"({"a":1,"a":2})"), "column 11: duplicate key `a`", JsonError);
  CHECK_THROWS_WITH_AS(parse_json(R"("abc)"), "column 5: unterminated string", JsonError);
}
