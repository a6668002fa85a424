// The Maestro's tty: open exclusively, raw 8N1, restore on close; writes and reads that never
// hang (non-blocking fd, poll with a deadline) and errors that say what to do about them.
#include "vergence/maestro/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <system_error>
#include <utility>

namespace vergence::maestro {
namespace {

constexpr int kWriteTimeoutMs = 1000;

std::string describe(int error) {
  return describeErrno(error);
}

int remainingMs(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - std::chrono::steady_clock::now());
  return left.count() < 0 ? 0 : static_cast<int>(left.count());
}

}  // namespace

SerialPort::SerialPort(std::string path) : path_(std::move(path)) {
  // Non-blocking: open must not wait for a carrier, and no read or write may block forever.
  fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (fd_ < 0) throw serialOpenError(path_, errno);
  try {
    if (!::isatty(fd_))
      throw SerialError(SerialErrorKind::Other, path_ + " is not a terminal device");
    // flock keeps a second vergence-server off the head even as root (TIOCEXCL does not).
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
      throw serialOpenError(path_, errno == EWOULDBLOCK ? EBUSY : errno);
    if (::ioctl(fd_, TIOCEXCL) != 0) fail("cannot get exclusive use of", errno);
    if (::tcgetattr(fd_, &original_) != 0) fail("cannot read the settings of", errno);
    restore_ = true;
    termios raw = original_;
    ::cfmakeraw(&raw);  // 8 data bits, no parity, no echo, no translation
    raw.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);  // one stop bit, no flow control
    raw.c_cflag |= CLOCAL | CREAD;
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    ::cfsetispeed(&raw, B115200);  // ignored by USB CDC, needed by a TTL serial adapter
    ::cfsetospeed(&raw, B115200);
    if (::tcsetattr(fd_, TCSANOW, &raw) != 0) fail("cannot configure", errno);
    ::tcflush(fd_, TCIOFLUSH);
  } catch (...) {
    close();
    throw;
  }
}

SerialPort::~SerialPort() {
  close();
}

SerialPort::SerialPort(SerialPort&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      original_(other.original_),
      restore_(std::exchange(other.restore_, false)) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    original_ = other.original_;
    restore_ = std::exchange(other.restore_, false);
  }
  return *this;
}

void SerialPort::close() noexcept {
  if (fd_ < 0) return;
  // Best effort: on a vanished device these fail, and there is nothing left to restore.
  if (restore_) ::tcsetattr(fd_, TCSANOW, &original_);
  ::ioctl(fd_, TIOCNXCL);
  ::close(fd_);  // also releases the flock
  fd_ = -1;
  restore_ = false;
}

void SerialPort::fail(const char* what, int error) const {
  if (error == EIO || error == ENXIO || error == ENODEV || error == EPIPE)
    throw SerialError(SerialErrorKind::Gone,
                      path_ + " vanished (" + describe(error) + "; USB unplugged?)");
  throw SerialError(SerialErrorKind::Other,
                    std::string(what) + " " + path_ + ": " + describe(error));
}

void SerialPort::writeAll(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) throw SerialError(SerialErrorKind::Gone, path_ + " is not open");
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(kWriteTimeoutMs);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) fail("cannot write to", errno);
    pollfd p{fd_, POLLOUT, 0};
    const int ready = ::poll(&p, 1, remainingMs(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) fail("cannot wait for", errno);
    if (ready == 0)
      throw SerialError(SerialErrorKind::Timeout,
                        path_ + " accepted no data for " + std::to_string(kWriteTimeoutMs) + " ms");
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) fail("cannot write to", EIO);
  }
}

std::vector<std::uint8_t> SerialPort::readExact(std::size_t count, int timeout_ms) {
  if (fd_ < 0) throw SerialError(SerialErrorKind::Gone, path_ + " is not open");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  std::vector<std::uint8_t> bytes(count);
  std::size_t done = 0;
  while (done < count) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, remainingMs(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) fail("cannot wait for", errno);
    if (ready == 0)
      throw SerialError(SerialErrorKind::Timeout,
                        path_ + " did not answer within " + std::to_string(timeout_ms) + " ms (" +
                            std::to_string(done) + " of " + std::to_string(count) +
                            " reply bytes; is it a Maestro, in USB Dual Port mode?)");
    if (!(p.revents & POLLIN)) fail("cannot read from", EIO);  // hangup or error, nothing to read
    const ssize_t n = ::read(fd_, bytes.data() + done, count - done);
    if (n > 0)
      done += static_cast<std::size_t>(n);
    else if (n == 0)
      fail("cannot read from", EIO);  // end of file on a tty: hung up
    else if (errno != EINTR && errno != EAGAIN)
      fail("cannot read from", errno);
  }
  return bytes;
}

void SerialPort::discardInput() {
  if (fd_ >= 0) ::tcflush(fd_, TCIFLUSH);
}

}  // namespace vergence::maestro
