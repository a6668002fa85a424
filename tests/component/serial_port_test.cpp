// The termios serial port over a pseudo-terminal: exact bytes, raw mode and its restoration,
// exclusive use, a silent device timing out instead of hanging, and a hangup.
#include "vergence/maestro/serial_port.hpp"

#include <gtest/gtest.h>
#include <termios.h>

#include "component/serial_pty_peer.hpp"

namespace vergence::maestro {
namespace {

using testing::PtyPeer;
using testing::TempDir;

TEST(SerialPort, WritesExactBytesAndReadsTheReply) {
  TempDir dir;
  PtyPeer peer(dir.path() / "tty");
  SerialPort port((dir.path() / "tty").string());
  peer.setPosition(2, 6000);
  const Bytes query{0x90, 0x02};
  port.writeAll(query);
  EXPECT_EQ(port.readExact(2, 2000), (Bytes{0x70, 0x17}));
  EXPECT_EQ(peer.take(2), query);
  // Bytes a cooked tty would translate (CR, LF, XON/XOFF, 0x7F, 0xFF) pass untouched.
  const Bytes awkward{0x84, 0x0A, 0x0D, 0x11, 0x13, 0x7F, 0x03, 0xFF, 0x00};
  port.writeAll(awkward);
  EXPECT_EQ(peer.take(awkward.size()), awkward);
}

TEST(SerialPort, RawWhileOpenAndOriginalSettingsRestoredOnClose) {
  TempDir dir;
  PtyPeer peer(dir.path() / "tty");
  termios before{};
  ASSERT_EQ(::tcgetattr(peer.slaveFd(), &before), 0);
  ASSERT_NE(before.c_lflag & ICANON, 0u);  // a fresh pty is cooked
  {
    SerialPort port((dir.path() / "tty").string());
    termios during{};
    ASSERT_EQ(::tcgetattr(peer.slaveFd(), &during), 0);
    EXPECT_EQ(during.c_lflag & (ICANON | ECHO | ISIG), 0u);
    EXPECT_EQ(during.c_oflag & OPOST, 0u);
    EXPECT_EQ(during.c_iflag & (ICRNL | IXON), 0u);
    EXPECT_EQ(during.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_EQ(during.c_cflag & (PARENB | CSTOPB), 0u);
  }
  termios after{};
  ASSERT_EQ(::tcgetattr(peer.slaveFd(), &after), 0);
  EXPECT_EQ(after.c_lflag, before.c_lflag);
  EXPECT_EQ(after.c_iflag, before.c_iflag);
  EXPECT_EQ(after.c_oflag, before.c_oflag);
}

TEST(SerialPort, SecondOpenIsRefusedWithAClearMessage) {
  TempDir dir;
  PtyPeer peer(dir.path() / "tty");
  const std::string path = (dir.path() / "tty").string();
  SerialPort first(path);
  try {
    SerialPort second(path);
    FAIL() << "a second open of " << path << " succeeded";
  } catch (const SerialError& error) {
    EXPECT_EQ(error.kind(), SerialErrorKind::Busy);
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("another process"), std::string::npos) << error.what();
  }
}

TEST(SerialPort, ReopensOnceTheFirstIsClosed) {
  TempDir dir;
  PtyPeer peer(dir.path() / "tty");
  const std::string path = (dir.path() / "tty").string();
  { SerialPort first(path); }
  EXPECT_NO_THROW(SerialPort second(path));
}

TEST(SerialPort, SilentDeviceTimesOutWithAnError) {
  TempDir dir;
  PtyPeer peer(dir.path() / "tty");
  peer.setSilent(true);
  SerialPort port((dir.path() / "tty").string());
  port.writeAll(Bytes{0x90, 0x00});
  try {
    port.readExact(2, 50);
    FAIL() << "a silent device answered";
  } catch (const SerialError& error) {
    EXPECT_EQ(error.kind(), SerialErrorKind::Timeout);
    EXPECT_NE(std::string(error.what()).find("did not answer"), std::string::npos) << error.what();
  }
}

TEST(SerialPort, HangupIsReportedAsGone) {
  TempDir dir;
  PtyPeer peer(dir.path() / "tty");
  SerialPort port((dir.path() / "tty").string());
  peer.hangUp();
  try {
    port.writeAll(Bytes{0x84, 0x00, 0x70, 0x2E});
    port.readExact(1, 1000);
    FAIL() << "no error after a hangup";
  } catch (const SerialError& error) {
    EXPECT_EQ(error.kind(), SerialErrorKind::Gone) << error.what();
    EXPECT_TRUE(error.deviceMissing());
    EXPECT_NE(std::string(error.what()).find("vanished"), std::string::npos) << error.what();
  }
}

TEST(SerialPort, MissingDeviceAndNonTerminalsAreNamed) {
  try {
    SerialPort port("/dev/vergence-no-such-tty");
    FAIL();
  } catch (const SerialError& error) {
    EXPECT_EQ(error.kind(), SerialErrorKind::NotFound);
    EXPECT_NE(std::string(error.what()).find("/dev/vergence-no-such-tty"), std::string::npos);
  }
  try {
    SerialPort port("/dev/null");
    FAIL();
  } catch (const SerialError& error) {
    EXPECT_EQ(error.kind(), SerialErrorKind::Other);
    EXPECT_NE(std::string(error.what()).find("not a terminal"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vergence::maestro
