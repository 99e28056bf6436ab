#include "tools/telemetry/viz_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "tools/telemetry/param_server.hpp"
#include "tools/telemetry/tf_channel.hpp"

namespace capstep::telemetry {
namespace {

using nlohmann::json;

constexpr std::string_view kRobotDescriptionParam = "/robot_description";

enum class Level { info = 0, warning = 1, error = 2 };

void status(VizClient& c, Level level, std::string_view message, const json& id = nullptr) {
  json s = {{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}};
  if (id.is_string()) s["id"] = id;
  c.send_text(s.dump());
}

json channel(std::uint32_t id, std::string_view topic, std::string_view schema_name,
             const std::string& schema) {
  return {{"id", id},           {"topic", topic},
          {"encoding", "json"}, {"schemaName", schema_name},
          {"schema", schema},   {"schemaEncoding", "jsonschema"}};
}

/// The reply text without its "error: " prefix and trailing newline.
std::string reason(std::string reply) {
  if (reply.rfind("error: ", 0) == 0) reply.erase(0, 7);
  while (!reply.empty() && reply.back() == '\n') reply.pop_back();
  return reply;
}

}  // namespace

void message_data_frame(std::uint32_t subscription, std::uint64_t log_time_ns,
                        std::string_view payload, std::string& out) {
  out.assign(13, '\0');
  out[0] = 0x01;
  set_subscription_id(subscription, out);
  for (int i = 0; i < 8; ++i) out[5 + i] = static_cast<char>((log_time_ns >> (8 * i)) & 0xFFU);
  out.append(payload);
}

void set_subscription_id(std::uint32_t subscription, std::string& frame) noexcept {
  for (int i = 0; i < 4; ++i) frame[1 + i] = static_cast<char>((subscription >> (8 * i)) & 0xFFU);
}

VizProtocol::VizProtocol(const control::RobotModel& model, std::string urdf, ParamServer* params)
    : robot_(model.name()), urdf_(std::move(urdf)), params_(params) {
  if (params_ != nullptr) last_values_ = params_->values();
  json channels = json::array();
  const auto& specs = run_channels();
  for (std::size_t i = 0; i < specs.size(); ++i)
    channels.push_back(channel(channel_id(static_cast<RunChannel>(i)), specs[i].topic,
                               specs[i].schema_name, specs[i].schema));
  channels.push_back(channel(tf_channel(), kTfTopic, kTfSchemaName, tf_schema()));
  channels.push_back(channel(robot_description_channel(), kRobotDescriptionTopic,
                             kRobotDescriptionSchemaName, robot_description_schema()));
  advertise_ = json{{"op", "advertise"}, {"channels", channels}}.dump();
}

void VizProtocol::greet(VizClient& c) const {
  const json info = {{"op", "serverInfo"},
                     {"name", "capstep"},
                     {"capabilities", json::array({"parameters", "parametersSubscribe"})},
                     {"supportedEncodings", json::array({"json"})},
                     {"metadata", {{"robot", robot_}}}};
  c.send_text(info.dump());
  c.send_text(advertise_);
}

std::optional<std::uint32_t> VizProtocol::handle(std::string_view request, VizClient& c) {
  try {
    return handle_request(request, c);
  } catch (const json::exception& e) {  // a field of the wrong type
    status(c, Level::error, std::string("malformed request: ") + e.what());
    return std::nullopt;
  }
}

std::optional<std::uint32_t> VizProtocol::handle_request(std::string_view request, VizClient& c) {
  const json r = json::parse(request, nullptr, false);
  if (r.is_discarded() || !r.is_object() || !r.contains("op") || !r["op"].is_string()) {
    status(c, Level::error, "not a JSON request with an \"op\"");
    return std::nullopt;
  }
  const std::string op = r["op"];
  const json id = r.value("id", json());
  std::optional<std::uint32_t> latched;
  if (op == "subscribe") {
    for (const json& s : r.value("subscriptions", json::array())) {
      const auto ch = s.value("channelId", std::uint32_t{0});
      const auto sub = s.value("id", std::uint32_t{0});
      if (ch == 0 || ch > robot_description_channel()) {
        status(c, Level::warning, "no channel " + std::to_string(ch));
        continue;
      }
      c.subscriptions()[ch] = sub;
      if (ch == robot_description_channel()) latched = sub;
    }
  } else if (op == "unsubscribe") {
    for (const json& sub : r.value("subscriptionIds", json::array()))
      std::erase_if(c.subscriptions(), [&](const auto& kv) { return sub == kv.second; });
  } else if (op == "subscribeParameterUpdates" || op == "unsubscribeParameterUpdates") {
    auto& subs = c.parameter_subscriptions();
    for (const json& n : r.value("parameterNames", json::array())) {
      if (op == "subscribeParameterUpdates")
        subs.insert(n.get<std::string>());
      else
        subs.erase(n.get<std::string>());
    }
  } else if (op == "getParameters" || op == "setParameters") {
    json names = json::array();
    if (op == "setParameters") {
      for (const json& p : r.value("parameters", json::array())) {
        const std::string name = p.value("name", "");
        names.push_back(name);
        const json& v = p.contains("value") ? p["value"] : json();
        if (name == kRobotDescriptionParam) {
          status(c, Level::error, name + " is the URDF the run loaded; read-only", id);
        } else if (params_ == nullptr) {
          status(c, Level::error, "this run has no live parameters (--no-params)", id);
        } else if (!v.is_number() || !std::isfinite(v.get<double>())) {
          status(c, Level::error,
                 name + ": '" + v.dump() + "' is not a finite number; nothing changed", id);
        } else {
          char text[32];
          std::snprintf(text, sizeof text, "%.15g", v.get<double>());
          const std::string reply = params_->handle("set " + name + " " + text);
          if (reply.rfind("ok", 0) != 0) status(c, Level::error, reason(reply), id);
        }
      }
      if (!id.is_string()) return latched;  // the spec: values come back only when asked by id
    } else {
      names = r.value("parameterNames", json::array());
    }
    const auto values = params_ != nullptr ? params_->values() : std::map<std::string, double>{};
    json out = json::array();
    const bool all = names.empty();
    auto want = [&](std::string_view n) {
      return all || std::find(names.begin(), names.end(), json(std::string(n))) != names.end();
    };
    if (want(kRobotDescriptionParam))
      out.push_back({{"name", kRobotDescriptionParam}, {"value", urdf_}});
    for (const auto& [name, value] : values)
      if (want(name)) out.push_back({{"name", name}, {"value", value}, {"type", "float64"}});
    json reply = {{"op", "parameterValues"}, {"parameters", out}};
    if (id.is_string()) reply["id"] = id;
    c.send_text(reply.dump());
  } else {
    status(c, Level::warning, "op " + op + " is not offered by this server");
  }
  return latched;
}

std::map<std::string, double> VizProtocol::changed_parameters() {
  std::map<std::string, double> now = params_->values(), changed;
  for (const auto& [name, value] : now) {
    const auto it = last_values_.find(name);
    if (it == last_values_.end() || it->second != value) changed[name] = value;
  }
  last_values_ = std::move(now);
  return changed;
}

void VizProtocol::send_updates(const std::map<std::string, double>& changed, VizClient& c) const {
  const auto& subs = c.parameter_subscriptions();
  if (subs.empty()) return;
  json out = json::array();
  for (const auto& [name, value] : changed)
    if (subs.count(name) != 0)
      out.push_back({{"name", name}, {"value", value}, {"type", "float64"}});
  if (!out.empty()) c.send_text(json{{"op", "parameterValues"}, {"parameters", out}}.dump());
}

}  // namespace capstep::telemetry
