// cpp-httplib's Stream over one accepted socket, with poll() timeouts. The library keeps its own
// private; the server needs one to run connections itself (see GuardedServer in http_server.cpp).
#pragma once

#include <array>
#include <string>

#include <httplib.h>

namespace vergence::api {

class SocketStream final : public httplib::Stream {
 public:
  SocketStream(int fd, int read_timeout_ms, int write_timeout_ms);

  bool is_readable() const override;
  bool is_writable() const override;  // writable within the timeout and the peer still there
  ssize_t read(char* ptr, std::size_t size) override;
  ssize_t write(const char* ptr, std::size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return fd_; }

  // Bytes already read from the socket and not yet consumed (a pipelined next request).
  bool hasBuffered() const { return offset_ < size_; }

 private:
  int fd_;
  int read_timeout_ms_;
  int write_timeout_ms_;
  std::array<char, 4096> buffer_{};
  std::size_t offset_ = 0;
  std::size_t size_ = 0;
};

// For code that answers a request before its body was read (an early refusal): asks the
// connection loop on this thread to close the connection once the answer is written, so that
// the unread body is never taken for the next request.
void closeConnectionAfterAnswer();
// True (once) when the request just processed on this thread asked for it.
bool takeCloseAfterAnswer();

}  // namespace vergence::api
