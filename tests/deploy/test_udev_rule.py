# docker/99-maestro.rules against recorded udevadm dumps: /dev/maestro only for the command port.
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import udev_rules  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))
RULES = os.path.join(SOURCE_DIR, "docker", "99-maestro.rules")
DATA = os.path.join(HERE, "data")


def load(name, action="add"):
    with open(os.path.join(DATA, name)) as f:
        return udev_rules.parseDump(f.read(), action)


def rules():
    with open(RULES) as f:
        return udev_rules.parseRules(f.read())


class MaestroRuleTest(unittest.TestCase):
    def testMicroMaestroCommandPortIsDevMaestro(self):
        result = udev_rules.evaluate(rules(), load("micro-maestro-6-if00.udevadm"))
        self.assertEqual(result.symlinks, ["maestro"])
        self.assertEqual(result.group, "dialout")
        self.assertEqual(result.mode, "0660")
        self.assertEqual(result.env.get("ID_MM_DEVICE_IGNORE"), "1")
        self.assertIn("systemd", result.tags)

    def testMicroMaestroTtlPortIsNotDevMaestro(self):
        result = udev_rules.evaluate(rules(), load("micro-maestro-6-if02.udevadm"))
        self.assertNotIn("maestro", result.symlinks)
        self.assertEqual(result.symlinks, ["maestro-ttl"])
        # ModemManager must leave the TTL port alone as well.
        self.assertEqual(result.env.get("ID_MM_DEVICE_IGNORE"), "1")

    def testMiniMaestroCommandPortIsDevMaestro(self):
        result = udev_rules.evaluate(rules(), load("mini-maestro-18-if00.udevadm"))
        self.assertEqual(result.symlinks, ["maestro"])
        self.assertEqual(result.group, "dialout")

    def testOtherVendorIsLeftAlone(self):
        dump = load("arduino-uno-if00.udevadm")
        result = udev_rules.evaluate(rules(), dump)
        self.assertEqual(result.symlinks, [])
        self.assertIsNone(result.group)
        self.assertIsNone(result.mode)
        self.assertNotIn("ID_MM_DEVICE_IGNORE", result.env)
        self.assertEqual(result.env, dump.properties)

    def testRemoveEventSetsNothing(self):
        result = udev_rules.evaluate(rules(), load("micro-maestro-6-if00.udevadm", action="remove"))
        self.assertEqual(result.symlinks, [])
        self.assertNotIn("ID_MM_DEVICE_IGNORE", result.env)


class EvaluatorTest(unittest.TestCase):
    """The evaluator itself: it must be able to say no, or the tests above prove nothing."""

    def evaluate(self, text, dump="micro-maestro-6-if00.udevadm"):
        return udev_rules.evaluate(udev_rules.parseRules(text), load(dump))

    def testAttrsOfTwoParentsNeverMatchTogether(self):
        # bInterfaceNumber is on the interface, idVendor on the USB device: as in udev, no match.
        text = 'SUBSYSTEM=="tty", ATTRS{idVendor}=="1ffb", ATTRS{bInterfaceNumber}=="00", SYMLINK+="x"\n'
        self.assertEqual(self.evaluate(text).symlinks, [])

    def testAttrsOfOneParentMatch(self):
        text = 'SUBSYSTEM=="tty", ATTRS{idVendor}=="1ffb", ATTRS{idProduct}=="0089", SYMLINK+="x"\n'
        self.assertEqual(self.evaluate(text).symlinks, ["x"])

    def testAlternativesAndNegation(self):
        text = ('ATTRS{idProduct}=="008a|0089", SYMLINK+="a"\n'
                # The root hub above has idProduct 0002 but not idVendor 1ffb: no single parent.
                'ATTRS{idVendor}=="1ffb", ATTRS{idProduct}!="0089", SYMLINK+="b"\n'
                'ATTRS{idProduct}!="0089", SYMLINK+="d"\n'
                'ATTR{nonexistent}!="x", SYMLINK+="e"\n'
                'SUBSYSTEM!="tty", SYMLINK+="c"\n')
        self.assertEqual(self.evaluate(text).symlinks, ["a", "d"])

    def testTrailingSpaceOfSysfsValueIsIgnored(self):
        text = 'ATTRS{bNumInterfaces}==" 5", SYMLINK+="a"\nATTRS{bNumInterfaces}=="5", SYMLINK+="b"\n'
        self.assertEqual(self.evaluate(text).symlinks, ["a"])

    def testGotoSkipsToLabel(self):
        text = 'SUBSYSTEM=="tty", GOTO="end"\nSYMLINK+="skipped"\nLABEL="end"\nSYMLINK+="after"\n'
        self.assertEqual(self.evaluate(text).symlinks, ["after"])

    def testEnvSetEarlierIsSeenLater(self):
        text = 'ENV{FOO}="1"\nENV{FOO}=="1", SYMLINK+="seen"\n'
        self.assertEqual(self.evaluate(text).symlinks, ["seen"])

    def testUnknownKeysAreRefused(self):
        with self.assertRaises(ValueError):
            self.evaluate('PROGRAM=="/bin/true", SYMLINK+="x"\n')
        with self.assertRaises(ValueError):
            self.evaluate('SUBSYSTEM=="tty", RUN+="/bin/true"\n')


if __name__ == "__main__":
    unittest.main()
