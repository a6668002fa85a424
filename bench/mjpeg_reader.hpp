// Benchmarks' helper: one MJPEG stream read on its own thread with a raw loopback socket,
// counting whole parts until told to stop. Shared by bench_streams and bench_status_load.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace vergence::bench {

class MjpegReader {
 public:
  MjpegReader(int port, const std::string& path, const std::atomic<bool>& stop)
      : thread_([this, port, path, &stop] { run(port, path, stop); }) {}
  std::uint64_t parts() const { return parts_.load(); }
  void resetCount() { parts_ = 0; }
  // The connection failed, or the server ended the stream before `stop` was set.
  bool failed() const { return failed_.load(); }

 private:
  void run(int port, const std::string& path, const std::atomic<bool>& stop) {
    // Close-on-exec: a child the bench starts (wrk) must not inherit the readers' sockets, it
    // sizes its event loop for its own connections and counts a higher fd as a connect error.
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval timeout{1, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      failed_ = true;
      ::close(fd);
      return;
    }
    const std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
    ::send(fd, request.data(), request.size(), 0);
    std::string buffer;
    std::vector<char> chunk(1 << 16);
    while (!stop.load()) {
      const ssize_t n = ::recv(fd, chunk.data(), chunk.size(), 0);
      if (n == 0) {
        failed_ = true;  // the server hung up on a stream that should run until we stop
        break;
      }
      if (n < 0) continue;  // timeout: look at `stop` again
      buffer.append(chunk.data(), static_cast<std::size_t>(n));
      countParts(buffer);
    }
    ::close(fd);
  }

  void countParts(std::string& buffer) {
    for (;;) {
      const auto length_at = buffer.find("Content-Length: ", 0);
      const auto headers_end = buffer.find("\r\n\r\n", length_at == std::string::npos ? 0 : length_at);
      if (length_at == std::string::npos || headers_end == std::string::npos) return;
      if (!seen_response_headers_) {  // the HTTP response's own headers, not a part
        seen_response_headers_ = true;
        buffer.erase(0, buffer.find("\r\n\r\n") + 4);
        continue;
      }
      const std::size_t length = std::stoul(buffer.substr(length_at + 16));
      const std::size_t part_end = headers_end + 4 + length + 2;
      if (buffer.size() < part_end) return;
      buffer.erase(0, part_end);
      parts_.fetch_add(1);
    }
  }

  std::atomic<std::uint64_t> parts_{0};
  std::atomic<bool> failed_{false};
  bool seen_response_headers_ = false;
  std::jthread thread_;  // last: it starts running once the members above exist
};

}  // namespace vergence::bench
