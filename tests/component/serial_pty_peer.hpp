// A test peer on the master side of a pseudo-terminal, standing in for a Maestro: it records
// every byte the driver sends, answers Get Position / Moving State / Errors (or stays silent),
// and can hang up, as an unplugged USB device does.
#pragma once

#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "vergence/maestro/command_decoder.hpp"
#include "vergence/maestro/protocol.hpp"

namespace vergence::testing {

class PtyPeer {
 public:
  // Creates the pty and points `link` (replacing an old link) at its slave side.
  explicit PtyPeer(const std::filesystem::path& link) : link_(link) {
    char name[256] = {};
    if (::openpty(&master_, &slave_, name, nullptr, nullptr) != 0)
      throw std::runtime_error("openpty failed");
    slave_name_ = name;
    std::filesystem::remove(link_);
    std::filesystem::create_symlink(slave_name_, link_);
    thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
  }
  ~PtyPeer() { hangUp(); }
  PtyPeer(const PtyPeer&) = delete;
  PtyPeer& operator=(const PtyPeer&) = delete;

  void setSilent(bool silent) {
    std::lock_guard lock(mutex_);
    silent_ = silent;
  }
  void setPosition(int channel, int qus) {
    std::lock_guard lock(mutex_);
    positions_[channel] = qus;
  }
  void setMoving(bool moving) {
    std::lock_guard lock(mutex_);
    moving_ = moving;
  }
  void setErrors(std::uint16_t bits) {
    std::lock_guard lock(mutex_);
    errors_ = bits;
  }
  // While held, replies are kept back (a device that takes its time, for as long as the test
  // wants); releasing sends them all.
  void holdReplies(bool hold) {
    std::vector<std::uint8_t> late;
    {
      std::lock_guard lock(mutex_);
      hold_ = hold;
      if (!hold) late.swap(held_);
    }
    if (!late.empty() && ::write(master_, late.data(), late.size()) < 0) return;
  }
  // Every command decoded so far, in order.
  std::vector<maestro::DecodedCommand> commands() {
    std::lock_guard lock(mutex_);
    return commands_;
  }
  // Waits (bounded) until `predicate(commands())` holds.
  bool waitForCommands(const std::function<bool(const std::vector<maestro::DecodedCommand>&)>& predicate) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, std::chrono::seconds(10), [&] { return predicate(commands_); });
  }

  // Everything received once at least `count` bytes are in (or after a generous bound).
  std::vector<std::uint8_t> waitForBytes(std::size_t count) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, std::chrono::seconds(10), [&] { return received_.size() >= count; });
    return received_;
  }
  std::vector<std::uint8_t> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }
  void clear() {
    std::lock_guard lock(mutex_);
    received_.clear();
    commands_.clear();
  }
  // Takes what has arrived, waiting for exactly `count` bytes.
  std::vector<std::uint8_t> take(std::size_t count) {
    auto bytes = waitForBytes(count);
    clear();
    return bytes;
  }

  // Closes both sides: the driver's next write or read fails as on an unplugged device.
  void hangUp() {
    if (master_ < 0) return;
    thread_.request_stop();
    if (thread_.joinable()) thread_.join();
    ::close(master_);
    ::close(slave_);
    master_ = slave_ = -1;
  }

  const std::string& slaveName() const { return slave_name_; }
  int slaveFd() const { return slave_; }

 private:
  void run(std::stop_token stop) {
    std::vector<std::uint8_t> buffer(256);
    while (!stop.stop_requested()) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0 || !(p.revents & POLLIN)) continue;
      const ssize_t n = ::read(master_, buffer.data(), buffer.size());
      if (n <= 0) continue;
      std::vector<std::uint8_t> reply;
      {
        std::lock_guard lock(mutex_);
        received_.insert(received_.end(), buffer.begin(), buffer.begin() + n);
        for (const auto& command :
             decoder_.feed(std::span(buffer.data(), static_cast<std::size_t>(n)))) {
          commands_.push_back(command);
          answer(command, reply);
        }
        if (hold_) {
          held_.insert(held_.end(), reply.begin(), reply.end());
          reply.clear();
        }
      }
      cv_.notify_all();
      if (!reply.empty() && ::write(master_, reply.data(), reply.size()) < 0) continue;
    }
  }

  // Like an instant Maestro: a position is the last target unless a test set one.
  void answer(const maestro::DecodedCommand& command, std::vector<std::uint8_t>& reply) {
    auto append = [&reply](const maestro::Bytes& b) {
      reply.insert(reply.end(), b.begin(), b.end());
    };
    using maestro::Command;
    if (command.command == Command::SetTarget) positions_[command.channel] = command.values[0];
    if (command.command == Command::SetMultipleTargets)
      for (std::size_t i = 0; i < command.values.size(); ++i)
        positions_[command.channel + i] = command.values[i];
    if (silent_) return;
    if (command.command == Command::GetPosition)
      append(maestro::encodePositionReply(positions_[command.channel]));
    if (command.command == Command::GetMovingState) append(maestro::encodeMovingReply(moving_));
    if (command.command == Command::GetErrors) append(maestro::encodeErrorsReply(errors_));
  }

  std::filesystem::path link_;
  int master_ = -1, slave_ = -1;
  std::string slave_name_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::uint8_t> received_;
  std::vector<maestro::DecodedCommand> commands_;
  bool hold_ = false;
  std::vector<std::uint8_t> held_;
  maestro::CommandDecoder decoder_;
  std::array<int, 24> positions_{};
  bool moving_ = false;
  std::uint16_t errors_ = 0;
  bool silent_ = false;
  std::jthread thread_;  // last: stopped before the members it uses go
};

// A fresh folder under the system temp dir for links, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "vergence-test-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace vergence::testing
