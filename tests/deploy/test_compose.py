# docker/compose.yaml: parses, its two profiles, devices, groups, config mounts, localhost port.
import json
import os
import re
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))
DOCKER_DIR = os.path.join(SOURCE_DIR, "docker")


def interpolate(value, environment=None):
    """Compose's ${VAR:-default} and ${VAR} substitution; an unset plain ${VAR} is an error."""
    environment = environment or {}

    def substitute(match):
        name, default = match.group(1), match.group(3)
        if name in environment:
            return environment[name]
        if default is None:
            raise KeyError(f"${{{name}}} has no default")
        return default

    return re.sub(r"\$\{([A-Za-z_][A-Za-z0-9_]*)(:-([^}]*))?\}", substitute, value)


def loadCompose():
    with open(os.path.join(DOCKER_DIR, "compose.yaml")) as f:
        return yaml.safe_load(f)


def loadConfig(name):
    with open(os.path.join(SOURCE_DIR, "config", name)) as f:
        return json.load(f)


def splitDevice(entry):
    host, container = interpolate(entry).split(":")[:2]
    return host, container


def splitVolume(entry):
    parts = interpolate(entry).split(":")
    return parts[0], parts[1], parts[2] if len(parts) > 2 else "rw"


class ComposeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.compose = loadCompose()
        cls.services = cls.compose["services"]

    def serviceWithProfile(self, profile):
        found = [s for s in self.services.values() if profile in s.get("profiles", [])]
        self.assertEqual(len(found), 1, f"exactly one service in profile {profile}")
        return found[0]

    def testEveryServiceHasAProfile(self):
        # Without a profile a service would start on a bare `docker compose up`.
        for name, service in self.services.items():
            self.assertTrue(service.get("profiles"), name)

    def testPortsArePublishedOnLocalhostOnly(self):
        for name, service in self.services.items():
            ports = service.get("ports", [])
            self.assertEqual(ports, ["127.0.0.1:8080:8080"], name)
            self.assertNotIn("network_mode", service, name)

    def testBuildUsesTheRepositoryRootAndTheDockerfile(self):
        for name, service in self.services.items():
            context = os.path.normpath(os.path.join(DOCKER_DIR, service["build"]["context"]))
            self.assertEqual(context, SOURCE_DIR, name)
            self.assertTrue(os.path.isfile(os.path.join(context, service["build"]["dockerfile"])), name)

    def testConfigIsMountedReadOnlyFromTheHost(self):
        expected = {"sim": "container-sim.json", "hardware": "container.json"}
        for profile, config_name in expected.items():
            volumes = self.serviceWithProfile(profile)["volumes"]
            mounts = [splitVolume(v) for v in volumes]
            config_mounts = [m for m in mounts if m[1] == "/etc/vergence/config.json"]
            self.assertEqual(len(config_mounts), 1, profile)
            source, _, mode = config_mounts[0]
            self.assertEqual(mode, "ro", profile)
            host_path = os.path.normpath(os.path.join(DOCKER_DIR, source))
            self.assertEqual(host_path, os.path.join(SOURCE_DIR, "config", config_name), profile)
            self.assertTrue(os.path.isfile(host_path), host_path)

    def testOverridingTheConfigPathIsHonoured(self):
        volume = self.serviceWithProfile("hardware")["volumes"][0]
        self.assertEqual(interpolate(volume, {"VERGENCE_CONFIG": "/srv/head.json"}),
                         "/srv/head.json:/etc/vergence/config.json:ro")

    def testHardwarePassesTheCamerasAndTheMaestro(self):
        service = self.serviceWithProfile("hardware")
        devices = [splitDevice(d) for d in service["devices"]]
        hosts = [h for h, _ in devices]
        self.assertIn("/dev/video0", hosts)
        self.assertIn("/dev/video2", hosts)
        self.assertTrue("/dev/ttyACM0" in hosts or "/dev/maestro" in hosts, hosts)
        # The container's side must be the names the container's config opens.
        config = loadConfig("container.json")
        inside = {c for _, c in devices}
        self.assertIn(config["cameras"]["left"], inside)
        self.assertIn(config["cameras"]["right"], inside)
        self.assertIn(config["servos"]["device"], inside)
        self.assertNotEqual(config["cameras"]["left"], config["cameras"]["right"])

    def testHardwareJoinsTheHostsDeviceGroups(self):
        groups = [interpolate(str(g)) for g in self.serviceWithProfile("hardware")["group_add"]]
        # Debian's video and dialout, overridable for hosts that number them otherwise.
        self.assertEqual(groups, ["44", "20"])
        overridden = [interpolate(str(g), {"VIDEO_GID": "985", "DIALOUT_GID": "986"})
                      for g in self.serviceWithProfile("hardware")["group_add"]]
        self.assertEqual(overridden, ["985", "986"])

    def testSimNeedsNoDevices(self):
        service = self.serviceWithProfile("sim")
        self.assertNotIn("devices", service)
        self.assertNotIn("group_add", service)
        config = loadConfig("container-sim.json")
        self.assertEqual(config["cameras"]["left"], "sim")
        self.assertEqual(config["cameras"]["right"], "sim")
        self.assertEqual(config["servos"]["device"], "sim")

    def testNoServiceIsPrivileged(self):
        for name, service in self.services.items():
            self.assertFalse(service.get("privileged", False), name)
            self.assertIn("ALL", service.get("cap_drop", []), name)

    def testStateIsANamedVolumeAtTheConfigsStateDir(self):
        # The root is read-only; state.dir of each profile's config is a named volume, written
        # by the server, and the two profiles do not share one.
        expected = {"sim": "container-sim.json", "hardware": "container.json"}
        names = set()
        for profile, config_name in expected.items():
            service = self.serviceWithProfile(profile)
            self.assertIs(service.get("read_only"), True, profile)
            state_dir = loadConfig(config_name)["state"]["dir"]
            self.assertEqual(state_dir, "/var/lib/vergence")
            mounts = [splitVolume(v) for v in service["volumes"] if splitVolume(v)[1] == state_dir]
            self.assertEqual(len(mounts), 1, profile)
            source, _, mode = mounts[0]
            self.assertEqual(mode, "rw", profile)
            self.assertNotIn("/", source, f"{profile}: {source} is a host path, not a named volume")
            self.assertIn(source, self.compose.get("volumes") or {}, f"{source} is not declared")
            names.add(source)
        self.assertEqual(len(names), 2)

    def testInterpolationRefusesAVariableWithoutDefault(self):
        with self.assertRaises(KeyError):
            interpolate("${NOT_SET_ANYWHERE}")


class ComposeTokenTest(unittest.TestCase):
    """The container binds 0.0.0.0, which the server allows only with an access token."""

    def testTheTokenComesFromTheEnvironmentOrIsGeneratedNeverWrittenHere(self):
        for name, service in loadCompose()["services"].items():
            environment = service.get("environment", {})
            self.assertIn("VERGENCE_TOKEN", environment, name)
            self.assertEqual(interpolate(environment["VERGENCE_TOKEN"]), "", name)
            self.assertEqual(interpolate(environment["VERGENCE_TOKEN"], {"VERGENCE_TOKEN": "x"}), "x", name)
        for config_name in ("container.json", "container-sim.json"):
            http = loadConfig(config_name)["http"]
            self.assertNotIn("token", http, config_name)
            self.assertEqual(http.get("token_file"), "token", config_name)
            self.assertTrue(http.get("generate_token"), config_name)
            self.assertEqual(loadConfig(config_name)["state"]["dir"], "/var/lib/vergence", config_name)


if __name__ == "__main__":
    unittest.main()
