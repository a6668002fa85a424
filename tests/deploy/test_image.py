# The container image built for real (podman, no Docker engine needed) and run from its own root.
"""Usage (`make test-image` does this): run.py test_image BUILD_DIR [--videoio]. Not in ctest's
set: it takes minutes and apt inside the build stage needs a Debian mirror. Without --videoio it
builds and checks the lean image (the default, vergence:latest's); with it the one with OpenCV's
videoio (VERGENCE_VIDEOIO=ON, vergence:videoio's).

1. A Debian 12 base: `mmdebstrap --variant=minbase bookworm` with the slim images' dpkg
   excludes (no docs, manuals, locales), cached as a tarball under BUILD_DIR/image-base/ and
   imported with `podman import` under the Dockerfile's base names, unless the engine already
   has images of those names (a user's own are never replaced).
2. `scripts/build-image.sh` (what `make image` runs) builds docker/Dockerfile with podman,
   `--pull=never` (nothing from a registry), `--format docker` (keeps the HEALTHCHECK).
3. The image's metadata: its user, health check, port, volume, entrypoint.
4. The image's root, mounted read-only with `podman image mount`, with a tmpfs-like folder on
   /tmp and a state folder on /var/lib/vergence (what compose mounts there), is entered with
   `chroot --userspec=10001:10001` (`podman run` needs more than some sandboxes allow): the
   image's entrypoint and command with its config, on a loopback port, must serve /api/health
   and a snapshot, pass the image's health check script run the same way, and leave on SIGTERM.
5. The variant: its label, whether OpenCV's videoio (and FFmpeg, GStreamer) is installed, and
   whether the server takes a video file as a camera (the lean one must refuse it at start,
   naming cameras.left).
Each phase's time and the image's size and biggest packages are printed; the figures are for
the report, nothing here asserts on time."""

import json
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.error
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))
BASE_TAGS = ("docker.io/library/debian:bookworm", "docker.io/library/debian:bookworm-slim")
IMAGE = "localhost/vergence:deploy-test"  # + "-videoio" for that variant
USER = "10001:10001"
# The folders Debian's official -slim images leave out (debuerreotype's slimify list).
SLIM_DPKG_OPTIONS = [
    "path-exclude=/usr/share/doc/*", "path-include=/usr/share/doc/*/copyright",
    "path-exclude=/usr/share/man/*", "path-exclude=/usr/share/info/*",
    "path-exclude=/usr/share/locale/*", "path-include=/usr/share/locale/locale.alias",
    "path-exclude=/usr/share/groff/*", "path-exclude=/usr/share/lintian/*",
    "path-exclude=/usr/share/linda/*",
]
# Bounds that end a hung step; nothing here measures speed.
BASE_TIMEOUT_S = 1800
BUILD_TIMEOUT_S = 3600
START_TIMEOUT_S = 60
STOP_TIMEOUT_S = 15


def run(command, timeout, **kwargs):
    return subprocess.run(command, capture_output=True, text=True, timeout=timeout, **kwargs)


def freePort():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def httpAnswer(port, path, timeout=3):
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}{path}", timeout=timeout) as response:
            return response.status, response.headers.get("Content-Type", ""), response.read()
    except urllib.error.HTTPError as error:
        return error.code, error.headers.get("Content-Type", ""), error.read()
    except (urllib.error.URLError, ConnectionError, socket.timeout):
        return None


def jpegSize(data):
    """(width, height) from a baseline or progressive JPEG's SOF segment; None if not a JPEG."""
    if data[:2] != b"\xff\xd8" or data[-2:] != b"\xff\xd9":
        return None
    i = 2
    while i + 9 < len(data):
        if data[i] != 0xFF:
            return None
        marker, length = data[i + 1], struct.unpack(">H", data[i + 2:i + 4])[0]
        if marker in (0xC0, 0xC1, 0xC2):
            height, width = struct.unpack(">HH", data[i + 5:i + 9])
            return width, height
        i += 2 + length
    return None


def step(name, started):
    print(f"test_image: {name}: {time.monotonic() - started:.0f} s", flush=True)


class Image:
    """Made once for the module: the base, the build, the mounted root."""
    build_dir = None
    videoio = False
    name = IMAGE
    root = None
    inspect = None
    base_size = 0


def ensureBase(build_dir):
    missing = [t for t in BASE_TAGS if run(["podman", "image", "exists", t], 60).returncode != 0]
    if not missing:
        print("test_image: base images present, left as they are", flush=True)
        Image.base_size = json.loads(run(["podman", "image", "inspect", BASE_TAGS[1]], 60).stdout)[0]["Size"]
        return
    started = time.monotonic()
    folder = os.path.join(build_dir, "image-base")
    os.makedirs(folder, exist_ok=True)
    tarball = os.path.join(folder, "bookworm-minbase-slim.tar")
    if os.path.isdir(tarball):  # left by a run before the format was named
        shutil.rmtree(tarball)
    if not os.path.isfile(tarball):
        partial = tarball + ".partial"
        # The format named, not left to the file name: mmdebstrap guesses it from the
        # extension, and "….tar.partial" made a directory.
        command = ["mmdebstrap", "--variant=minbase", "--format=tar", "--quiet"]
        command += [f"--dpkgopt={option}" for option in SLIM_DPKG_OPTIONS]
        command += ["bookworm", partial]
        result = run(command, BASE_TIMEOUT_S)
        if result.returncode != 0:
            raise AssertionError("mmdebstrap failed:\n" + result.stdout + result.stderr)
        os.replace(partial, tarball)
        step("mmdebstrap (cached for later runs)", started)
    result = run(["podman", "import", tarball, missing[0]], BASE_TIMEOUT_S)
    if result.returncode != 0:
        raise AssertionError("podman import failed:\n" + result.stderr)
    for tag in missing[1:]:
        subprocess.run(["podman", "tag", missing[0], tag], check=True, timeout=60)
    Image.base_size = json.loads(run(["podman", "image", "inspect", missing[0]], 60).stdout)[0]["Size"]
    step("podman import of the base", started)


def setUpModule():
    if len(sys.argv) < 2 or sys.argv[2:] not in ([], ["--videoio"]):
        raise AssertionError("usage: run.py test_image BUILD_DIR [--videoio] (make test-image passes it)")
    for tool in ("podman", "mmdebstrap", "chroot"):
        if shutil.which(tool) is None:
            raise AssertionError(f"{tool} is missing: scripts/install-deps.sh installs it")
    Image.build_dir = os.path.abspath(sys.argv[1])
    Image.videoio = sys.argv[2:] == ["--videoio"]
    Image.name = IMAGE + ("-videoio" if Image.videoio else "")
    ensureBase(Image.build_dir)

    started = time.monotonic()
    previous = run(["podman", "image", "inspect", "--format", "{{.Id}}", Image.name], 60).stdout.strip()
    environment = dict(os.environ, VERGENCE_IMAGE_ENGINE="podman")
    variant = ["--videoio"] if Image.videoio else []
    result = run(["bash", os.path.join(SOURCE_DIR, "scripts", "build-image.sh"), *variant, "--tag", Image.name,
                  "--", "--pull=never"], BUILD_TIMEOUT_S, env=environment)
    if result.returncode != 0:
        raise AssertionError("the image build failed:\n" + result.stdout[-6000:] + result.stderr[-4000:])
    step("podman build", started)
    Image.inspect = json.loads(run(["podman", "image", "inspect", Image.name], 60).stdout)[0]
    if previous and previous != Image.inspect["Id"]:
        run(["podman", "rmi", previous], 120)  # this test's image of an older source tree

    mounted = run(["podman", "image", "mount", Image.name], 120)
    if mounted.returncode != 0:
        raise AssertionError("podman image mount failed:\n" + mounted.stderr)
    Image.root = mounted.stdout.strip()


def tearDownModule():
    if Image.root:
        run(["podman", "image", "unmount", Image.name], 120)


def installedPackages():
    """Package name -> installed size (kB) in the image's root."""
    packages = run(["chroot", Image.root, "dpkg-query", "-W", "-f", "${Installed-Size}\t${Package}\n"], 60)
    if packages.returncode != 0:
        raise AssertionError("dpkg-query in the image's root failed:\n" + packages.stderr)
    return {name: int(kb or 0) for kb, name in (line.split("\t") for line in packages.stdout.splitlines())}


def healthcheck():
    # podman's inspect keeps it beside Config, docker's inside it.
    found = Image.inspect.get("Healthcheck") or Image.inspect["Config"].get("Healthcheck")
    if not found:
        raise AssertionError("the image has no health check (built without --format docker?)")
    return found


class ImageTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.config = Image.inspect["Config"]

    def testMetadataKeepsUserHealthCheckPortAndVolume(self):
        self.assertEqual(self.config["User"], "vergence")
        # --format docker keeps the health check (an OCI image would have none).
        self.assertEqual(healthcheck()["Test"], ["CMD", "/usr/local/bin/vergence-healthcheck"])
        self.assertIn("8080/tcp", self.config["ExposedPorts"])
        self.assertEqual(list(self.config["Volumes"]), ["/var/lib/vergence"])
        self.assertEqual(self.config["Entrypoint"][0], "/usr/local/bin/vergence-server")
        self.assertEqual(self.config["Cmd"], ["--config", "/etc/vergence/config.json"])

    def testRootIsReadOnlyAndTheUserOwnsTheStateFolder(self):
        with self.assertRaises(OSError):
            open(os.path.join(Image.root, "usr", "local", "written-by-the-test"), "w")
        info = os.stat(os.path.join(Image.root, "var", "lib", "vergence"))
        self.assertEqual((info.st_uid, info.st_gid), (10001, 10001))

    def testReportSizeAndPackages(self):
        size = Image.inspect["Size"]
        rows = sorted((kb, name) for name, kb in installedPackages().items())
        print(f"test_image: {'videoio' if Image.videoio else 'lean'} image: {size / 1e6:.0f} MB "
              f"({(size - Image.base_size) / 1e6:.0f} MB above the {Image.base_size / 1e6:.0f} MB base), "
              f"{len(rows)} packages; the biggest:", flush=True)
        for kb, name in reversed(rows[-16:]):
            print(f"test_image:   {kb / 1024:7.1f} MB  {name}", flush=True)
        self.assertGreater(size, Image.base_size)

    def testTheVariantIsTheOneAskedFor(self):
        labels = self.config.get("Labels") or {}
        self.assertEqual(labels.get("org.vergence.videoio"), "ON" if Image.videoio else "OFF")
        installed = installedPackages()
        # videoio and what only it brings: FFmpeg's codecs, GStreamer.
        for package in ("libopencv-videoio406", "libavcodec59", "libgstreamer1.0-0"):
            self.assertEqual(package in installed, Image.videoio, package)
        self.assertNotIn("libopencv-imgcodecs406", installed)

    def testAVideoFileCameraIsReadOnlyWithVideoio(self):
        # The image's hardware config with a video file as the left camera, checked by the
        # image's server as its user: the lean image must refuse it, naming the key.
        with open(os.path.join(Image.root, "usr/local/share/vergence/config/container.json")) as f:
            config = json.load(f)
        config["cameras"]["left"] = "/usr/local/share/vergence/clip.avi"
        scratch = tempfile.TemporaryDirectory(prefix="vergence-image-")
        self.addCleanup(scratch.cleanup)
        os.chmod(scratch.name, 0o755)
        target = os.path.join(Image.root, "tmp")
        result = run(["mount", "--bind", scratch.name, target], 30)
        self.assertEqual(result.returncode, 0, f"mount --bind {scratch.name} {target}: {result.stderr}")
        self.addCleanup(run, ["umount", target], 30)
        with open(os.path.join(scratch.name, "video.json"), "w") as f:
            json.dump(config, f)
        environment = dict(item.split("=", 1) for item in self.config.get("Env", []))
        checked = run(self.chrooted(["/usr/local/bin/vergence-server", "--config", "/tmp/video.json",
                                     "--check-config"], environment), 60)
        if Image.videoio:
            self.assertEqual(checked.returncode, 0, checked.stderr)
        else:
            self.assertEqual(checked.returncode, 2, checked.stdout + checked.stderr)
            self.assertIn('cameras.left: "/usr/local/share/vergence/clip.avi"', checked.stderr)
            self.assertIn("this build has no videoio", checked.stderr)

    def chrooted(self, command, environment):
        """The command as the image would run it: its user, its working folder, its environment."""
        env = [f"{k}={v}" for k, v in environment.items()]
        return ["chroot", f"--userspec={USER}", Image.root, "/usr/bin/env", "-i", "-C",
                self.config.get("WorkingDir") or "/", *env, *command]

    def testServerRunsFromTheImageRootAsItsUser(self):
        scratch = tempfile.TemporaryDirectory(prefix="vergence-image-")
        self.addCleanup(scratch.cleanup)
        # What compose mounts over the read-only root: a tmpfs on /tmp, the state volume.
        mounts = []
        for inside in ("tmp", "var/lib/vergence"):
            outside = os.path.join(scratch.name, inside.replace("/", "-"))
            os.makedirs(outside)
            os.chown(outside, 10001, 10001)
            target = os.path.join(Image.root, inside)
            result = run(["mount", "--bind", outside, target], 30)
            self.assertEqual(result.returncode, 0, f"mount --bind {outside} {target}: {result.stderr}")
            mounts.append(target)
            self.addCleanup(run, ["umount", target], 30)

        environment = dict(item.split("=", 1) for item in self.config.get("Env", []))
        self.assertEqual(environment.get("XDG_CACHE_HOME"), "/tmp")
        port = freePort()
        # The image's own entrypoint and command; only the address is moved to loopback.
        command = self.config["Entrypoint"] + self.config["Cmd"] + ["--bind", "127.0.0.1", "--port", str(port)]
        log = open(os.path.join(scratch.name, "server.log"), "w+")
        self.addCleanup(log.close)
        started = time.monotonic()
        process = subprocess.Popen(self.chrooted(command, environment), stdout=log, stderr=log)
        self.addCleanup(self.stopIfRunning, process)

        deadline = time.monotonic() + START_TIMEOUT_S
        while True:
            answer = httpAnswer(port, "/api/health")
            if answer is not None and answer[0] == 200:
                break
            if process.poll() is not None or time.monotonic() > deadline:
                log.seek(0)
                self.fail(f"no healthy /api/health (last answer {answer}):\n{log.read()}")
            time.sleep(0.2)
        step("server healthy from the image root", started)
        health = json.loads(answer[2])
        self.assertEqual(health["state"], "ok", health)
        with open(f"/proc/{process.pid}/status") as f:
            uids = [line.split()[1:] for line in f if line.startswith("Uid:")][0]
        self.assertEqual(set(uids), {"10001"})

        status, content_type, body = httpAnswer(port, "/snapshot/left.jpg")
        self.assertEqual(status, 200)
        self.assertEqual(content_type, "image/jpeg")
        self.assertEqual(jpegSize(body), (640, 480))  # the image's config: 640x480
        index = httpAnswer(port, "/")
        self.assertEqual(index[0], 200)
        self.assertIn(b"<html", index[2].lower())

        check_env = dict(environment, VERGENCE_PORT=str(port), VERGENCE_HEALTH_TIMEOUT_S="5")
        check = run(self.chrooted(healthcheck()["Test"][1:], check_env), 30)
        self.assertEqual(check.returncode, 0, check.stderr)

        process.send_signal(signal.SIGTERM)
        self.assertEqual(process.wait(timeout=STOP_TIMEOUT_S), 0)
        # ... and the same check says no once nothing answers.
        self.assertNotEqual(run(self.chrooted(healthcheck()["Test"][1:], check_env), 30).returncode, 0)

    @staticmethod
    def stopIfRunning(process):
        if process.poll() is None:
            process.kill()
            process.wait(timeout=STOP_TIMEOUT_S)


if __name__ == "__main__":
    unittest.main()
