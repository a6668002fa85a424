// vergence-sim-maestro as a child process on a pty, driven by the real termios driver through
// the symlink it makes: targets set, positions read back (the pulse), the link removed on exit.
#include "vergence/build_paths.hpp"
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "component/serial_pty_peer.hpp"
#include "vergence/maestro/maestro_servo_controller.hpp"

extern char** environ;

namespace vergence::maestro {
namespace {

using testing::TempDir;

const std::filesystem::path kTool =
    std::filesystem::path(VERGENCE_BINARY_DIR) / "vergence-sim-maestro";

class SimMaestroProcess {
 public:
  explicit SimMaestroProcess(const std::filesystem::path& link) {
    const std::string tool = kTool.string(), link_arg = link.string();
    std::vector<char*> argv{const_cast<char*>(tool.c_str()),
                            const_cast<char*>("--link"),
                            const_cast<char*>(link_arg.c_str()),
                            const_cast<char*>("--slew-deg-s"),
                            const_cast<char*>("500"),
                            nullptr};
    if (::posix_spawn(&pid_, tool.c_str(), nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~SimMaestroProcess() {
    if (pid_ > 0) stop();
  }
  // SIGTERM, then the exit status.
  int stop() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

// Waits (bounded, not timed) for the link to appear.
bool waitForLink(const std::filesystem::path& link) {
  for (int i = 0; i < 500; ++i) {
    if (std::filesystem::is_symlink(link) && std::filesystem::exists(link)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

TEST(SimMaestroPty, RealDriverTalksToTheSimulatedMaestro) {
  ASSERT_TRUE(std::filesystem::exists(kTool)) << kTool << " not built";
  TempDir dir;
  const auto link = dir.path() / "ttyVERGENCE";
  SimMaestroProcess process(link);
  ASSERT_TRUE(process.started());
  ASSERT_TRUE(waitForLink(link)) << "no link at " << link;

  ServosConfig config;
  for (Joint joint : kAllJoints) config.joint(joint).channel = static_cast<int>(joint);
  config.device = link.string();
  config.read_timeout_ms = 2000;
  rig::SteadyClock clock;
  {
    MaestroServoController servos(config, clock);
    ASSERT_TRUE(servos.status().connected) << servos.status().error;
    EXPECT_TRUE(servos.setTargets({6000, 7000, 9000, 0}));  // 9000 clamped to 8000 by the driver
    EXPECT_EQ(servos.position(Joint::Pan), 6000);           // the pulse, at once: not the horn
    EXPECT_EQ(servos.position(Joint::Tilt), 7000);
    EXPECT_EQ(servos.position(Joint::Left), 8000);
    EXPECT_EQ(servos.position(Joint::Right), 0);
    EXPECT_EQ(servos.moving(), false);  // no speed limit: the pulses are already there
    EXPECT_EQ(servos.readErrors(), 0);
    EXPECT_TRUE(servos.status().error.empty()) << servos.status().error;
  }
  {
    // The speed limit ramps the pulse: read back right away it is still short of the target.
    config.joint(Joint::Pan).speed_deg_s = 1;  // 0.448 qus per 10 ms: rounds up to 1 unit
    MaestroServoController servos(config, clock);
    ASSERT_TRUE(servos.status().connected) << servos.status().error;
    servos.setTargets({7000, 7000, 8000, 0});
    const auto pan = servos.position(Joint::Pan);
    ASSERT_TRUE(pan.has_value());
    EXPECT_GE(*pan, 6000);
    EXPECT_LT(*pan, 7000);
    EXPECT_EQ(servos.moving(), true);
  }
  const int status = process.stop();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_FALSE(std::filesystem::is_symlink(link)) << "the link was left behind";
}

}  // namespace
}  // namespace vergence::maestro
