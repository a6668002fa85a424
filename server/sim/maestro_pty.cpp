// A pseudo-terminal in front of the simulated Maestro: bytes in, replies out.
#include "vergence/sim/maestro_pty.hpp"

#include <poll.h>
#include <pty.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "vergence/log/log.hpp"

namespace vergence::sim {

namespace {

bool writeAll(int fd, const std::vector<std::uint8_t>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

MaestroPty::MaestroPty(SimulatedMaestro& maestro, const std::string& link, const std::string& key)
    : maestro_(maestro), link_(link) {
  termios raw{};
  ::cfmakeraw(&raw);
  char name[256] = {};
  if (::openpty(&master_, &slave_, name, &raw, nullptr) != 0) {
    throw std::runtime_error(key + ": cannot open a pseudo-terminal: " + std::strerror(errno));
  }
  slave_name_ = name;
  struct stat st {};
  if (::lstat(link.c_str(), &st) == 0) {
    if (!S_ISLNK(st.st_mode)) {
      ::close(master_);
      ::close(slave_);
      throw std::runtime_error(key + ": " + link + " exists and is not a symlink; not replacing it");
    }
    ::unlink(link.c_str());
  }
  if (::symlink(name, link.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::close(master_);
    ::close(slave_);
    throw std::runtime_error(key + ": cannot link " + link + ": " + why);
  }
  thread_ = std::jthread([this](std::stop_token stop) { serve(stop); });
}

MaestroPty::~MaestroPty() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
  ::unlink(link_.c_str());
  ::close(slave_);
  ::close(master_);
}

void MaestroPty::serve(std::stop_token stop) {
  std::vector<std::uint8_t> buffer(256);
  while (!stop.stop_requested()) {
    pollfd p{master_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::read(master_, buffer.data(), buffer.size());
    if (n <= 0) {
      ::usleep(10000);  // no client has the slave open right now
      continue;
    }
    const auto reply = maestro_.receive(std::span(buffer.data(), static_cast<std::size_t>(n)));
    if (!reply.empty() && !writeAll(master_, reply)) {
      log::warn("sim", "the simulated Maestro's reply on " + link_ + " was lost");
    }
  }
}

}  // namespace vergence::sim
