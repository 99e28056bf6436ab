// The telemetry JSON builder: separators through nesting, shortest float text, null for
// non-finite numbers, escapes; its output parses back to the same values.
#include "tools/telemetry/json_writer.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>

namespace {

using capstep::telemetry::JsonWriter;

TEST(JsonWriter, NestsObjectsAndArraysWithTheRightCommas) {
  JsonWriter w;
  w.begin_object().field("a", 1).key("b").begin_array().value(0.5F).value(2.0).end_array();
  w.key("c").begin_object().field("x", true).end_object().field("d", "t\"x").end_object();
  EXPECT_EQ(w.view(), R"({"a":1,"b":[0.5,2],"c":{"x":true},"d":"t\"x"})");
  const auto j = nlohmann::json::parse(w.view());
  EXPECT_EQ(j["d"], "t\"x");
}

TEST(JsonWriter, WritesFloatsInTheirShortestRoundTripForm) {
  JsonWriter w;
  w.begin_array().value(0.1F).value(-1.25e-7F).end_array();
  EXPECT_EQ(w.view(), "[0.1,-1.25e-07]");
  EXPECT_EQ(nlohmann::json::parse(w.view())[0].get<float>(), 0.1F);
}

TEST(JsonWriter, WritesNullForNonFiniteNumbersAndFixedDecimals) {
  JsonWriter w;
  w.begin_array().value(std::numeric_limits<double>::quiet_NaN());
  w.value(std::numeric_limits<float>::infinity()).fixed(1.5, 3).end_array();
  EXPECT_EQ(w.view(), "[null,null,1.500]");
  w.clear();
  w.begin_array().fixed(1.5, 3).fixed(1e300, 6).end_array();  // past fixed notation's buffer
  EXPECT_EQ(w.view(), "[1.500,1e+300]");
  w.clear();
  w.begin_object().field("s", "a\nb").end_object();
  EXPECT_EQ(w.view(), R"({"s":"a\u000ab"})");
}

}  // namespace
