// A Pololu Maestro in software: it takes the raw serial bytes (compact or Pololu protocol,
// through the same codec the real driver uses), answers Get Position / Moving State / Errors
// with the real reply bytes, clamps targets to its stored channel limits, and models each
// channel's pulse and servo horn in the time of a rig::Clock.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <vector>

#include "vergence/maestro/command_decoder.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/sim/servo_physics.hpp"

namespace vergence::sim {

class SimulatedMaestro {
 public:
  // One entry per channel. Six channels make it a Micro Maestro, which (like the real one)
  // refuses Set Multiple Targets as a protocol error; 12, 18 or 24 make a Mini Maestro.
  // Physics start at clock.now().
  SimulatedMaestro(const rig::Clock& clock, std::vector<ServoPhysicsParams> channels,
                   int device_number = 12);

  // Bytes as they arrive on the serial line (any split); returns the reply bytes, if any.
  std::vector<std::uint8_t> receive(std::span<const std::uint8_t> bytes);

  // Sees every byte received, as it arrives, before it is executed (tests decode the stream
  // a driver wrote). Called under the Maestro's lock: it must not call back into it.
  using ByteObserver = std::function<void(std::span<const std::uint8_t>)>;
  void setByteObserver(ByteObserver observer);
  // Sets error bits as the device would on a fault (Get Errors reports and clears them).
  void raiseErrors(std::uint16_t bits);

  int channelCount() const { return static_cast<int>(channels_.size()); }
  // At clock.now(); hornPositionAt for an explicit time (an exposure time, say). Time only
  // moves forward: an earlier time than the simulation has reached answers the current state,
  // and a later one moves the simulation on (commands after it take effect from there).
  double hornPosition(int channel) const;
  double hornPositionAt(int channel, double time_s) const;
  int pulsePosition(int channel) const;  // what Get Position answers
  int target(int channel) const;
  bool moving() const;  // what Get Moving State answers
  bool hornMoving(int channel) const;
  std::uint16_t errors() const;  // pending error bits (Get Errors clears them)
  std::uint64_t commandsReceived() const;
  const ServoPhysicsParams& params(int channel) const;

 private:
  void advanceLocked(double time_s) const;
  void executeLocked(const maestro::DecodedCommand& command, std::vector<std::uint8_t>& reply);
  void setTargetLocked(int channel, int target_qus);
  bool validChannel(int channel) const;

  const rig::Clock& clock_;
  int device_number_;
  mutable std::mutex mutex_;
  mutable std::vector<ServoPhysics> channels_;
  maestro::CommandDecoder decoder_;
  std::uint16_t errors_ = 0;
  std::uint64_t commands_ = 0;
  ByteObserver observer_;
};

}  // namespace vergence::sim
