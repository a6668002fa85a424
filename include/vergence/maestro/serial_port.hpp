// A real tty for the Maestro: raw 8N1 through termios, exclusive (TIOCEXCL and flock), the
// original settings restored on close, complete writes, and reads that time out instead of
// hanging on a silent device. Every failure is a SerialError naming the path and the cause.
#pragma once

#include <termios.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vergence/maestro/serial_error.hpp"

namespace vergence::maestro {

class SerialPort {
 public:
  // Opens and configures `path`; throws SerialError.
  explicit SerialPort(std::string path);
  ~SerialPort();
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // All of `bytes`, retrying short writes and EINTR; throws SerialError.
  void writeAll(std::span<const std::uint8_t> bytes);
  // Exactly `count` bytes within `timeout_ms` overall; throws SerialError (Timeout when the
  // device stays silent, Gone on a hangup).
  std::vector<std::uint8_t> readExact(std::size_t count, int timeout_ms);
  // Drops unread input (a late reply after a timeout must not answer the next question).
  void discardInput();

  const std::string& path() const { return path_; }
  bool isOpen() const { return fd_ >= 0; }

 private:
  void close() noexcept;
  [[noreturn]] void fail(const char* what, int error) const;

  std::string path_;
  int fd_ = -1;
  termios original_{};
  bool restore_ = false;
};

}  // namespace vergence::maestro
