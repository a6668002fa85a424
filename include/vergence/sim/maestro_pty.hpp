// The simulated Maestro served on a pseudo-terminal as well, so another program (a second
// server, a test rig, the Maestro Control Center's protocol) can drive the simulated head as it
// would a real one: the bytes go through its termios driver, and the simulated cameras show
// what it commanded. The slave side is linked at a path the user chooses.
#pragma once

#include <string>
#include <thread>

#include "vergence/sim/simulated_maestro.hpp"

namespace vergence::sim {

class MaestroPty {
 public:
  // Opens the pseudo-terminal and links its slave at `link` (an old symlink there is replaced,
  // anything else is refused). Throws std::runtime_error saying why, naming `key`.
  MaestroPty(SimulatedMaestro& maestro, const std::string& link, const std::string& key);
  ~MaestroPty();  // stops serving, removes the link
  MaestroPty(const MaestroPty&) = delete;
  MaestroPty& operator=(const MaestroPty&) = delete;

  const std::string& slaveName() const { return slave_name_; }
  const std::string& link() const { return link_; }

 private:
  void serve(std::stop_token stop);

  SimulatedMaestro& maestro_;
  std::string link_;
  std::string slave_name_;
  int master_ = -1;
  int slave_ = -1;  // held open, so the master never sees a hangup between clients
  std::jthread thread_;
};

}  // namespace vergence::sim
