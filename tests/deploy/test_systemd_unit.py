# docker/vergence.service: the unit's promises as text, then systemd's own verify and security.
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))
UNIT = os.path.join(SOURCE_DIR, "docker", "vergence.service")
INSTALLED_BINARY = "/usr/local/bin/vergence-server"
MAX_EXPOSURE = 3.0  # systemd-analyze security: 0 (locked down) .. 10 (exposed)


def parseUnit(text):
    """(section, key, value) triples in order; keys such as DeviceAllow= repeat."""
    entries, section = [], None
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line[0] in "#;":
            continue
        if line.startswith("["):
            section = line.strip("[]")
            continue
        key, _, value = line.partition("=")
        entries.append((section, key.strip(), value.strip()))
    return entries


def values(entries, section, key):
    return [v for s, k, v in entries if s == section and k == key]


def serverBinary():
    return sys.argv[1] if len(sys.argv) > 1 else None


class UnitTextTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(UNIT) as f:
            cls.entries = parseUnit(f.read())

    def one(self, key, section="Service"):
        found = values(self.entries, section, key)
        self.assertEqual(len(found), 1, key)
        return found[0]

    def testStartsTheInstalledServerWithEtcConfig(self):
        self.assertEqual(self.one("ExecStart").split(),
                         [INSTALLED_BINARY, "--config", "/etc/vergence/config.json"])

    def testRestartsOnFailureButNotOnABadConfig(self):
        self.assertEqual(self.one("Restart"), "on-failure")
        self.assertEqual(self.one("RestartPreventExitStatus"), "2")

    def testRunsUnprivilegedWithTheDeviceGroups(self):
        dynamic = values(self.entries, "Service", "DynamicUser")
        user = values(self.entries, "Service", "User")
        self.assertTrue(dynamic == ["yes"] or (user and user[0] not in ("root", "0")))
        groups = self.one("SupplementaryGroups").split()
        self.assertIn("video", groups)
        self.assertIn("dialout", groups)
        self.assertEqual(self.one("CapabilityBoundingSet"), "")

    def testCanReachTheCamerasAndTheMaestro(self):
        # PrivateDevices= would hide them; DevicePolicy=closed needs them allowed by name.
        self.assertNotIn("yes", values(self.entries, "Service", "PrivateDevices"))
        allowed = [v.split()[0] for v in values(self.entries, "Service", "DeviceAllow")]
        self.assertIn("char-video4linux", allowed)
        self.assertIn("char-ttyACM", allowed)
        self.assertEqual(self.one("DevicePolicy"), "closed")

    def testStateGoesToItsOwnStateDirectory(self):
        # ProtectSystem=strict leaves it nowhere else to write: the default state.dir ("state")
        # is relative to the working directory, which is the unit's StateDirectory.
        self.assertEqual(self.one("ProtectSystem"), "strict")
        self.assertEqual(self.one("StateDirectory"), "vergence")
        self.assertEqual(self.one("WorkingDirectory"), "/var/lib/vergence")

    def testIsEnabledForBoot(self):
        self.assertEqual(self.one("WantedBy", "Install"), "multi-user.target")


@unittest.skipIf(shutil.which("systemd-analyze") is None, "systemd-analyze is not installed")
class SystemdAnalyzeTest(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.TemporaryDirectory(prefix="vergence-unit-")
        self.addCleanup(self.folder.cleanup)
        binary = serverBinary()
        if binary is None or not os.access(binary, os.X_OK):
            self.skipTest("needs the built vergence-server as argument")
        with open(UNIT) as f:
            # verify checks that ExecStart= exists; point it at the build's binary.
            text = f.read().replace(INSTALLED_BINARY, os.path.abspath(binary))
        self.unit = self.write("vergence.service", text)

    def write(self, name, text):
        path = os.path.join(self.folder.name, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def analyze(self, *args):
        return subprocess.run(["systemd-analyze", *args], capture_output=True, text=True,
                              timeout=60, cwd=self.folder.name)

    def testVerifyFindsNothingToSay(self):
        result = self.analyze("verify", self.unit)
        self.assertEqual(result.returncode, 0, result.stderr)
        complaints = [line for line in (result.stdout + result.stderr).splitlines()
                      if "vergence.service" in line]
        self.assertEqual(complaints, [])

    def testVerifyWouldComplainAboutAnUnknownKey(self):
        # The check above is only worth something if verify reads our file at all.
        bad = self.write("vergence-bad.service", "[Service]\nExecStrat=/bin/true\nExecStart=/bin/true\n")
        result = self.analyze("verify", bad)
        self.assertIn("ExecStrat", result.stdout + result.stderr)

    def testExposureIsLow(self):
        result = self.analyze("security", "--offline=true", "--no-pager", self.unit)
        match = re.search(r"Overall exposure level for vergence\.service: ([0-9.]+)", result.stdout)
        self.assertIsNotNone(match, result.stdout + result.stderr)
        self.assertLessEqual(float(match.group(1)), MAX_EXPOSURE)


if __name__ == "__main__":
    unittest.main()
