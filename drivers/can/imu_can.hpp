#pragma once
/// The IMU + compass on CAN for the loop: a CanSocket filtered to the Xsens IDs, drained once
/// per cycle, decoded into complete samples; a stale or missing IMU (and a bus-off controller)
/// is flagged with its age. configure() may allocate and throw; poll()/fill() are loop functions.
#include <array>
#include <cstdint>

#include "drivers/can/can_socket.hpp"
#include "drivers/can/xsens.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::can {

struct ImuCanConfig {
  XsensIds ids{};
  std::uint32_t required_fields = field::kDefaultRequired;
  /// Error classes to receive (all by default).
  std::uint32_t error_mask = 0x1FFFFFFFu;
};

class ImuCan {
 public:
  ImuCan(CanSocket socket, const ImuCanConfig& config = {});

  /// Installs the ID filters and error mask.
  void configure();
  /// Drains pending frames; returns true when a new complete sample arrived. Loop function.
  bool poll() noexcept;
  /// Copies the latest sample into `imu` (SI, the IMU's frame), with valid/stale/age. Loop function.
  void fill(ImuSample& imu) const noexcept;

  const XsensSample& latest() const noexcept { return latest_; }
  bool has_sample() const noexcept { return has_sample_; }
  std::uint32_t age_cycles() const noexcept { return age_cycles_; }
  const CanSocket& socket() const noexcept { return socket_; }
  CanSocket& socket() noexcept { return socket_; }
  const XsensDecoder& decoder() const noexcept { return decoder_; }

  static constexpr std::size_t kFramesPerPoll = 64;

 private:
  CanSocket socket_;
  ImuCanConfig config_;
  XsensDecoder decoder_;
  XsensSample latest_{};
  bool has_sample_ = false;
  bool fresh_ = false;
  std::uint32_t age_cycles_ = 0;
  std::array<Frame, kFramesPerPoll> frames_{};
};

}  // namespace capstep::can
