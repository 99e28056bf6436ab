// The run's channels: every schema is JSON with a title equal to its schema name, and every
// message an encoder writes parses and has exactly the properties (and nested properties) its
// schema declares, with the JSON types it declares.
#include "tools/telemetry/run_channels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

using namespace capstep;
using namespace capstep::telemetry;
using nlohmann::json;

bool type_matches(const json& value, const std::string& type) {
  if (value.is_null()) return type == "number";  // non-finite numbers
  if (type == "number") return value.is_number();
  if (type == "integer") return value.is_number_integer();
  if (type == "string") return value.is_string();
  if (type == "boolean") return value.is_boolean();
  if (type == "array") return value.is_array();
  if (type == "object") return value.is_object();
  return false;
}

/// Every key of `msg` is declared by `schema` and vice versa, recursively.
void expect_conforms(const json& msg, const json& schema, const std::string& where) {
  const std::string type = schema.at("type");
  ASSERT_TRUE(type_matches(msg, type)) << where << ": " << msg.dump() << " is not " << type;
  if (type == "object" && schema.contains("properties")) {
    const json& props = schema["properties"];
    for (auto it = msg.begin(); it != msg.end(); ++it)
      EXPECT_TRUE(props.contains(it.key())) << where << "." << it.key() << " not in the schema";
    for (auto it = props.begin(); it != props.end(); ++it) {
      ASSERT_TRUE(msg.contains(it.key())) << where << "." << it.key() << " missing";
      expect_conforms(msg[it.key()], it.value(), where + "." + it.key());
    }
  } else if (type == "array") {
    for (const json& item : msg) expect_conforms(item, schema.at("items"), where + "[]");
  }
}

json schema_of(RunChannel c) {
  return json::parse(run_channels()[static_cast<std::size_t>(c)].schema);
}

TEST(RunChannels, SchemasAreJsonTitledByTheirNames) {
  for (const RunChannelSpec& s : run_channels()) {
    const json j = json::parse(s.schema);
    EXPECT_EQ(j.at("title"), s.schema_name) << s.topic;
    EXPECT_EQ(s.topic.front(), '/');
  }
}

TEST(RunChannels, EveryEncoderWritesWhatItsSchemaDeclares) {
  control::CycleRecord r;
  r.t_s = 12.5;
  r.cycle = 12500;
  r.y_m = 0.01F;
  r.flags = control::kCycleWalking | control::kCyclePushed;
  r.push_n_s = 4.5F;
  TelemetrySample s;
  s.joint_count = 3;
  s.q_rad = {0.1F, -0.2F, 0.3F};
  s.stamp_ns = 12'500'000'000;
  const std::vector<std::string> names = {"j0", "j1", "j2"};
  JsonWriter w;
  auto check = [&](RunChannel c) {
    SCOPED_TRACE(std::string(run_channels()[static_cast<std::size_t>(c)].topic));
    expect_conforms(json::parse(w.view()), schema_of(c), "msg");
  };
  encode_cycle(r, std::nan(""), 0.2, w);
  check(RunChannel::cycle);
  EXPECT_TRUE(json::parse(w.view())["true_com_y_in_support_m"].is_null());
  encode_joint_states(s, 1'700'000'000'123'456'789ULL, names, w);
  check(RunChannel::joint_states);
  const json js = json::parse(w.view());
  EXPECT_EQ(js["timestamp"]["sec"], 1'700'000'000);
  EXPECT_EQ(js["timestamp"]["nsec"], 123'456'789);
  EXPECT_EQ(js["name"][2], "j2");
  EXPECT_FLOAT_EQ(js["position_rad"][1].get<float>(), -0.2F);
  encode_attitude(s, 1, w);
  check(RunChannel::attitude);
  EXPECT_EQ(json::parse(w.view())["pose"]["orientation"]["w"], 1.0);
  encode_com(s, 12.5, w);
  check(RunChannel::com);
  encode_servos(s, 1, names, w);
  check(RunChannel::servos);
  EXPECT_EQ(json::parse(w.view())["status"][0], "ok");
  encode_push(r, w);
  check(RunChannel::pushes);
  encode_fall(r, w);
  check(RunChannel::falls);
  encode_event(1.0, "walk_start", "", w);
  check(RunChannel::events);
}

TEST(RunClock, MovesStampsOntoTheWallClockByOneOffset) {
  RunClock c;
  const std::uint64_t a = c.to_log_time(5'000'000'000);
  const std::uint64_t b = c.to_log_time(6'000'000'000);
  EXPECT_EQ(b - a, 1'000'000'000U);
  EXPECT_GT(a, 1'600'000'000'000'000'000ULL);  // after 2020
}

}  // namespace
