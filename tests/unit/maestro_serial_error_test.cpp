// The serial open failures name the path and the usual cause (these are hard to provoke for
// real in a test: root ignores permissions, and only real hardware has ModemManager on it).
#include <gtest/gtest.h>

#include <cerrno>

#include "vergence/maestro/serial_error.hpp"

namespace vergence::maestro {
namespace {

bool contains(const SerialError& error, const std::string& text) {
  return std::string(error.what()).find(text) != std::string::npos;
}

TEST(MaestroSerialError, PermissionDeniedPointsAtDialout) {
  const SerialError error = serialOpenError("/dev/ttyACM0", EACCES);
  EXPECT_EQ(error.kind(), SerialErrorKind::Permission);
  EXPECT_TRUE(contains(error, "/dev/ttyACM0"));
  EXPECT_TRUE(contains(error, "not in the dialout group"));
  EXPECT_FALSE(error.deviceMissing());
}

TEST(MaestroSerialError, BusyPointsAtModemManager) {
  for (int errno_value : {EBUSY, EWOULDBLOCK}) {
    const SerialError error = serialOpenError("/dev/ttyACM0", errno_value);
    EXPECT_EQ(error.kind(), SerialErrorKind::Busy);
    EXPECT_TRUE(contains(error, "another process, often ModemManager, holds it")) << error.what();
  }
}

TEST(MaestroSerialError, MissingAndVanishedAreWorthRetrying) {
  const SerialError missing = serialOpenError("/dev/ttyACM0", ENOENT);
  EXPECT_EQ(missing.kind(), SerialErrorKind::NotFound);
  EXPECT_TRUE(contains(missing, "/dev/ttyACM0 does not exist"));
  EXPECT_TRUE(missing.deviceMissing());
  for (int errno_value : {EIO, ENXIO, ENODEV}) {
    const SerialError gone = serialOpenError("/dev/ttyACM1", errno_value);
    EXPECT_EQ(gone.kind(), SerialErrorKind::Gone);
    EXPECT_TRUE(contains(gone, "/dev/ttyACM1 vanished"));
    EXPECT_TRUE(gone.deviceMissing());
  }
  const SerialError other = serialOpenError("/dev/x", EINVAL);
  EXPECT_EQ(other.kind(), SerialErrorKind::Other);
  EXPECT_TRUE(contains(other, "cannot open /dev/x"));
}

}  // namespace
}  // namespace vergence::maestro
