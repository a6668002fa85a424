// poll()-based socket reads and writes for the HTTP connections (no FD_SETSIZE limit).
#include "vergence/api/socket_stream.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace vergence::api {
namespace {

thread_local bool t_close_after_answer = false;

int pollFor(int fd, short events, int timeout_ms) {
  pollfd p{fd, events, 0};
  int n;
  do {
    n = ::poll(&p, 1, timeout_ms);
  } while (n < 0 && errno == EINTR);
  return n > 0 && (p.revents & (events | POLLHUP | POLLERR)) != 0 ? n : (n < 0 ? -1 : 0);
}

void addressOf(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  const int rc = peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&address), &length)
                      : ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  if (rc != 0) return;
  if (address.ss_family == AF_INET) {
    port = ntohs(reinterpret_cast<sockaddr_in*>(&address)->sin_port);
  } else if (address.ss_family == AF_INET6) {
    port = ntohs(reinterpret_cast<sockaddr_in6*>(&address)->sin6_port);
  } else {
    return;
  }
  char host[NI_MAXHOST] = {};
  if (::getnameinfo(reinterpret_cast<sockaddr*>(&address), length, host, sizeof host, nullptr, 0, NI_NUMERICHOST) == 0) {
    ip = host;
  }
}

}  // namespace

SocketStream::SocketStream(int fd, int read_timeout_ms, int write_timeout_ms)
    : fd_(fd), read_timeout_ms_(read_timeout_ms), write_timeout_ms_(write_timeout_ms) {}

bool SocketStream::is_readable() const { return hasBuffered() || pollFor(fd_, POLLIN, read_timeout_ms_) > 0; }

bool SocketStream::is_writable() const {
  if (pollFor(fd_, POLLOUT, write_timeout_ms_) <= 0) return false;
  // Still connected? A readable socket whose peek finds nothing has been closed by the peer.
  if (pollFor(fd_, POLLIN, 0) == 0) return true;
  char probe;
  ssize_t n;
  do {
    n = ::recv(fd_, &probe, 1, MSG_PEEK | MSG_DONTWAIT);
  } while (n < 0 && errno == EINTR);
  return n > 0 || (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK));
}

ssize_t SocketStream::read(char* ptr, std::size_t size) {
  if (hasBuffered()) {
    const std::size_t n = std::min(size, size_ - offset_);
    std::memcpy(ptr, buffer_.data() + offset_, n);
    offset_ += n;
    return static_cast<ssize_t>(n);
  }
  if (pollFor(fd_, POLLIN, read_timeout_ms_) <= 0) return -1;
  ssize_t n;
  if (size < buffer_.size()) {
    do {
      n = ::recv(fd_, buffer_.data(), buffer_.size(), 0);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) return n;
    const std::size_t got = static_cast<std::size_t>(n);
    const std::size_t give = std::min(size, got);
    std::memcpy(ptr, buffer_.data(), give);
    offset_ = give;
    size_ = got;
    return static_cast<ssize_t>(give);
  }
  do {
    n = ::recv(fd_, ptr, size, 0);
  } while (n < 0 && errno == EINTR);
  return n;
}

ssize_t SocketStream::write(const char* ptr, std::size_t size) {
  if (!is_writable()) return -1;
  ssize_t n;
  do {
    n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
  } while (n < 0 && errno == EINTR);
  return n;
}

void closeConnectionAfterAnswer() { t_close_after_answer = true; }

bool takeCloseAfterAnswer() {
  const bool wanted = t_close_after_answer;
  t_close_after_answer = false;
  return wanted;
}

void SocketStream::get_remote_ip_and_port(std::string& ip, int& port) const { addressOf(fd_, true, ip, port); }

void SocketStream::get_local_ip_and_port(std::string& ip, int& port) const { addressOf(fd_, false, ip, port); }

}  // namespace vergence::api
