// Open failures in words that say what to do: the common causes of a Maestro that will not open.
#include "vergence/maestro/serial_error.hpp"

#include <cerrno>
#include <system_error>

namespace vergence::maestro {

std::string describeErrno(int error) {
  return std::system_category().message(error);
}

SerialError serialOpenError(const std::string& path, int error) {
  switch (error) {
    case ENOENT:
      return SerialError(
          SerialErrorKind::NotFound,
          path +
              " does not exist (is the Maestro plugged in? its command port is the first "
              "of its two ttyACM devices)");
    case EACCES:
    case EPERM:
      return SerialError(SerialErrorKind::Permission,
                         "cannot open " + path +
                             ": permission denied (the user is not in the dialout group: "
                             "`sudo usermod -aG dialout $USER`, then log in again)");
    case EBUSY:
    case EWOULDBLOCK:
      return SerialError(
          SerialErrorKind::Busy,
          path +
              " is busy: another process, often ModemManager, holds it (stop it, or tell it to "
              "ignore the Maestro with a udev rule; or another vergence-server is running)");
    case EIO:
    case ENXIO:
    case ENODEV:
      return SerialError(SerialErrorKind::Gone,
                         path + " vanished (" + describeErrno(error) + "; USB unplugged?)");
    default:
      return SerialError(SerialErrorKind::Other,
                         "cannot open " + path + ": " + describeErrno(error));
  }
}

}  // namespace vergence::maestro
