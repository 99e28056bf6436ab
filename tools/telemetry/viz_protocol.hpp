#pragma once
/// The Foxglove WebSocket protocol's JSON side for the live stream (viz_server.hpp): serverInfo
/// and advertise on connect, the binary message frame, and the client's requests: subscribe,
/// unsubscribe, getParameters, setParameters (onto ParamServer, its validation and messages),
/// subscribeParameterUpdates / unsubscribeParameterUpdates (changes from any path, `capstep
/// param` included, pushed as parameterValues).
/// Channel ids: the run's channels are RunChannel + 1, then /tf, then /robot_description.
/// Stream thread, not the loop.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "control/model/robot_model.hpp"
#include "tools/telemetry/run_channels.hpp"
#include "tools/telemetry/viz_client.hpp"

namespace capstep::telemetry {

class ParamServer;

/// The stream's channel id of a run channel.
constexpr std::uint32_t channel_id(RunChannel c) noexcept {
  return static_cast<std::uint32_t>(c) + 1;
}

/// Writes a message data frame's payload into `out`: opcode 0x01, the subscription id (uint32),
/// the receive time (uint64 ns), the message (all little-endian).
void message_data_frame(std::uint32_t subscription, std::uint64_t log_time_ns,
                        std::string_view json, std::string& out);
/// Changes the subscription id of a frame written by message_data_frame.
void set_subscription_id(std::uint32_t subscription, std::string& frame) noexcept;

class VizProtocol {
 public:
  /// `params`: the live parameters, or null (only /robot_description then).
  VizProtocol(const control::RobotModel& model, std::string urdf, ParamServer* params);

  std::uint32_t tf_channel() const noexcept { return channel_id(RunChannel::count); }
  std::uint32_t robot_description_channel() const noexcept { return tf_channel() + 1; }
  const std::string& urdf() const noexcept { return urdf_; }

  /// serverInfo and advertise, to a client whose handshake just finished.
  void greet(VizClient& c) const;
  /// One text request of client `c`; replies go into its queue. Returns the subscription id
  /// when it subscribed to /robot_description (the caller sends it the URDF).
  std::optional<std::uint32_t> handle(std::string_view request, VizClient& c);
  /// Sends the parameters that changed since the last call to the clients subscribed to them.
  template <typename Clients>
  void push_parameter_updates(Clients& clients) {
    if (params_ == nullptr) return;
    const auto changed = changed_parameters();
    if (changed.empty()) return;
    for (auto& c : clients) send_updates(changed, *c);
  }

 private:
  std::optional<std::uint32_t> handle_request(std::string_view request, VizClient& c);
  std::map<std::string, double> changed_parameters();
  void send_updates(const std::map<std::string, double>& changed, VizClient& c) const;

  std::string robot_;
  std::string urdf_;
  ParamServer* params_;
  std::string advertise_;                      // built once: the channels never change
  std::map<std::string, double> last_values_;  // as last pushed
};

}  // namespace capstep::telemetry
