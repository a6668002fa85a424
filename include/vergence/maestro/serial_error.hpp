// A serial port failure with its kind, so the driver can tell "the device vanished" (reopen
// later) from "it did not answer" (report, keep the port) and say which in plain words.
#pragma once

#include <stdexcept>
#include <string>

namespace vergence::maestro {

enum class SerialErrorKind {
  NotFound,    // ENOENT: no such device (unplugged, wrong path)
  Permission,  // EACCES: the user is not in the dialout group
  Busy,        // EBUSY / lock held: another process has the port
  Gone,        // EIO, ENXIO, ENODEV, hangup: the device vanished while open
  Timeout,     // no reply within the read timeout
  Other,
};

class SerialError : public std::runtime_error {
 public:
  SerialError(SerialErrorKind kind, const std::string& message)
      : std::runtime_error(message), kind_(kind) {}
  SerialErrorKind kind() const { return kind_; }
  // The device is not there (any more): worth reopening later.
  bool deviceMissing() const {
    return kind_ == SerialErrorKind::Gone || kind_ == SerialErrorKind::NotFound;
  }

 private:
  SerialErrorKind kind_;
};

// The error for open(2) failing on `path` with `error` (an errno value): ENOENT, EACCES,
// EBUSY / EWOULDBLOCK (a lock held), EIO / ENXIO / ENODEV, or anything else.
SerialError serialOpenError(const std::string& path, int error);
std::string describeErrno(int error);

}  // namespace vergence::maestro
