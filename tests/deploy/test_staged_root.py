# The image's file tree without an engine: stage it as the Dockerfile does, check it, run it.
"""Usage (ctest does this): run.py test_staged_root SERVER_BINARY BUILD_DIR

docker/stage-install.sh (the very script the Dockerfile's build stage runs) installs the build
into a temporary DESTDIR. The Dockerfile's runtime COPY list is checked against that tree in
both directions, the runtime packages (of the image variant this build is: its
VERGENCE_WITH_VIDEOIO is the Dockerfile's VERGENCE_VIDEOIO) against the libraries the staged
binaries link, and the
staged server is started from the staged folder with the container's sim configuration (its
image paths re-rooted at the staged folder) and must serve /api/health, the staged dashboard
and pass the image's own health check. The hardware configuration runs too, with stand-ins
for its devices: none (it must stay up and report itself unhealthy), then the staged
vergence-sim-maestro on a pty and a video file for the cameras (a jog must move the pan; a
build without videoio must refuse the video file at start instead, naming cameras.left)."""

import copy
import http.server
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.error
import urllib.request

import dockerfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))
PREFIX = "/usr/local"
# Bounds that end a hung test; nothing here measures speed.
STAGE_TIMEOUT_S = 300
START_TIMEOUT_S = 60
STOP_TIMEOUT_S = 15
# In every Debian base image (apt itself links them), so the runtime stage need not list them.
BASE_IMAGE_PACKAGES = {"libc6", "libgcc-s1", "libstdc++6"}


def readDockerfile():
    with open(os.path.join(SOURCE_DIR, "docker", "Dockerfile")) as f:
        return dockerfile.parseDockerfile(f.read())


def freePort():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def isElf(path):
    with open(path, "rb") as f:
        return f.read(4) == b"\x7fELF"


def neededLibraries(path):
    out = subprocess.run(["readelf", "-d", path], capture_output=True, text=True, check=True,
                         timeout=60).stdout
    return [line.split("[", 1)[1].split("]", 1)[0] for line in out.splitlines() if "(NEEDED)" in line]


def lddPaths(path):
    """soname -> resolved path (None when ldd says 'not found')."""
    out = subprocess.run(["ldd", path], capture_output=True, text=True, check=True, timeout=60).stdout
    resolved = {}
    for line in out.splitlines():
        if "=>" not in line:
            continue
        name, _, rest = line.strip().partition(" => ")
        resolved[name] = None if rest.startswith("not found") else rest.split(" (")[0]
    return resolved


def owningPackage(path):
    """dpkg -S on the path as ldd gives it, then on its /usr-merged twin and its real path."""
    candidates = [path, os.path.realpath(path)]
    for p in list(candidates):
        if p.startswith("/usr/lib/"):
            candidates.append(p[len("/usr"):])
        elif p.startswith("/lib/"):
            candidates.append("/usr" + p)
    for candidate in candidates:
        result = subprocess.run(["dpkg", "-S", candidate], capture_output=True, text=True, timeout=60)
        if result.returncode == 0:
            return result.stdout.split(":", 1)[0].strip()
    return None


def sigtermBlocked(pid):
    """True once the process blocks SIGTERM (for sigwait), from /proc/PID/status's SigBlk mask."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("SigBlk:"):
                    return bool(int(line.split()[1], 16) & (1 << (signal.SIGTERM - 1)))
    except FileNotFoundError:
        pass
    return False


def reroot(config, stage):
    """The container config with its image paths moved under the staged root, and its state
    folder (a volume in the container: the generated token lives there) beside the root, since
    the image itself stays read-only."""
    config = copy.deepcopy(config)
    for section, key in (("http", "web_root"), ("sim", "face_image")):
        value = config.get(section, {}).get(key, "")
        if value.startswith("/"):
            config[section][key] = stage + value
    config.setdefault("state", {})["dir"] = stateFolder(stage)
    return config


def buildVideoio(build_dir):
    """ON or OFF: the build's VERGENCE_WITH_VIDEOIO, from its CMakeCache.txt."""
    with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
        for line in f:
            if line.startswith("VERGENCE_WITH_VIDEOIO:"):
                value = line.strip().partition("=")[2].upper()
                return "ON" if value in ("ON", "1", "TRUE", "YES", "Y") else "OFF"
    raise AssertionError(f"{build_dir}/CMakeCache.txt has no VERGENCE_WITH_VIDEOIO")


def stateFolder(stage):
    return os.path.join(os.path.dirname(stage), "state")


def stateToken(stage):
    """The access token the server generated at its first start (config http.token_file)."""
    with open(os.path.join(stateFolder(stage), "token")) as f:
        return f.readline().strip()


def httpGet(port, path, timeout=5):
    with urllib.request.urlopen(f"http://127.0.0.1:{port}{path}", timeout=timeout) as response:
        return response.status, response.read()


def httpAnswer(port, path, timeout=2):
    """(status, body) for any HTTP answer, error statuses included; None when nothing answers."""
    try:
        return httpGet(port, path, timeout)
    except urllib.error.HTTPError as error:
        return error.code, error.read()
    except (urllib.error.URLError, ConnectionError, socket.timeout):
        return None


def httpPost(port, path, document, timeout=5, token=None):
    headers = {"Content-Type": "application/json"}
    if token:
        headers["Authorization"] = f"Bearer {token}"
    request = urllib.request.Request(f"http://127.0.0.1:{port}{path}", method="POST",
                                     data=json.dumps(document).encode(), headers=headers)
    try:
        with urllib.request.urlopen(request, timeout=timeout) as response:
            return response.status, response.read()
    except urllib.error.HTTPError as error:
        return error.code, error.read()


class Staged:
    """The staged root, made once for the module (setUpModule) and shared by the tests."""
    folder = None
    stage = None
    build_dir = None


def setUpModule():
    if len(sys.argv) < 3:
        raise unittest.SkipTest("needs SERVER_BINARY BUILD_DIR (ctest passes them)")
    Staged.build_dir = os.path.abspath(sys.argv[2])
    Staged.folder = tempfile.TemporaryDirectory(prefix="vergence-stage-")
    Staged.stage = os.path.join(Staged.folder.name, "root")
    result = subprocess.run(["bash", os.path.join(SOURCE_DIR, "docker", "stage-install.sh"),
                             Staged.build_dir, Staged.stage],
                            capture_output=True, text=True, timeout=STAGE_TIMEOUT_S)
    if result.returncode != 0:
        Staged.folder.cleanup()
        raise AssertionError("stage-install.sh failed:\n" + result.stdout + result.stderr)


def tearDownModule():
    if Staged.folder is not None:
        Staged.folder.cleanup()


class StagedFixture(unittest.TestCase):
    """Helpers on the staged root; the test classes below use it."""

    @classmethod
    def setUpClass(cls):
        cls.folder = Staged.folder
        cls.stage = Staged.stage
        cls.stages = readDockerfile()
        cls.runtime = cls.stages[-1]
        cls.server = cls.stage + PREFIX + "/bin/vergence-server"

    def staged(self, image_path):
        return self.stage + image_path

    def copies(self):
        for instruction in self.runtime.all("COPY"):
            flags, sources, destination = dockerfile.copyFlags(instruction)
            self.assertEqual(flags.get("from"), "build")
            for source in sources:
                yield source[len("/stage"):], destination

    def runtimePackages(self):
        """What the runtime stage installs for an image of this build: the build's
        VERGENCE_WITH_VIDEOIO is the Dockerfile's VERGENCE_VIDEOIO."""
        values = self.runtime.argValues(VERGENCE_VIDEOIO=buildVideoio(Staged.build_dir))
        packages = set()
        for run in self.runtime.all("RUN"):
            packages.update(dockerfile.aptInstallPackages(run.args, values))
        return packages

    def stagedExecutables(self):
        folder = self.staged(PREFIX + "/bin")
        paths = [os.path.join(folder, name) for name in sorted(os.listdir(folder))]
        return [p for p in paths if os.access(p, os.X_OK) and isElf(p)]

    def loadConfig(self, image_path):
        with open(self.staged(image_path)) as f:
            return json.load(f)

    def startStagedServer(self, port, config=None, name="staged-sim", healthy=True):
        """Starts the staged binary from the staged folder and waits for /api/health: a 200
        when `healthy`, else any answer. Returns the process and that answer."""
        if config is None:
            config = reroot(self.loadConfig("/etc/vergence/config.json"), self.stage)
        config_path = os.path.join(self.folder.name, f"{name}.json")
        with open(config_path, "w") as f:
            json.dump(config, f)
        log = open(os.path.join(self.folder.name, f"{name}-{port}.log"), "w+")
        self.addCleanup(log.close)
        process = subprocess.Popen([self.server, "--config", config_path, "--bind", "127.0.0.1",
                                    "--port", str(port)], cwd=self.stage, stdout=log, stderr=log)
        self.addCleanup(self.stopIfRunning, process)
        deadline = time.monotonic() + START_TIMEOUT_S
        while time.monotonic() < deadline:
            if process.poll() is not None:
                log.seek(0)
                self.fail(f"server exited with {process.returncode}:\n{log.read()}")
            answer = httpAnswer(port, "/api/health")
            if answer is not None and (answer[0] == 200 or not healthy):
                return process, answer
            time.sleep(0.2)
        log.seek(0)
        self.fail(f"no /api/health within {START_TIMEOUT_S} s:\n{log.read()}")

    @staticmethod
    def stopIfRunning(process):
        if process.poll() is None:
            process.kill()
            process.wait(timeout=STOP_TIMEOUT_S)

    def healthcheck(self, port):
        environment = dict(os.environ, VERGENCE_PORT=str(port), VERGENCE_HEALTH_TIMEOUT_S="5")
        return subprocess.run([self.staged(PREFIX + "/bin/vergence-healthcheck")], env=environment,
                              capture_output=True, text=True, timeout=30)

    def stagedTree(self):
        tree = {}
        for root, _, files in os.walk(self.stage):
            for name in files:
                path = os.path.join(root, name)
                tree[os.path.relpath(path, self.stage)] = os.stat(path).st_mtime_ns
        return tree


class StagedRootTest(StagedFixture):
    """The staged tree against the Dockerfile, and the image's default (sim) configuration."""

    # --- the COPY list against the staged tree ---

    def testEveryCopySourceIsStaged(self):
        copies = list(self.copies())
        self.assertTrue(copies)
        for source, destination in copies:
            self.assertTrue(os.path.exists(self.staged(source)), source)
            self.assertEqual(source, destination, "the image keeps the staged layout")
        self.assertTrue(os.access(self.server, os.X_OK))
        self.assertTrue(os.access(self.staged(PREFIX + "/bin/vergence-healthcheck"), os.X_OK))

    def testEveryStagedFileIsCopiedIntoTheImage(self):
        sources = [s.rstrip("/") for s, _ in self.copies()]
        for root, _, files in os.walk(self.stage):
            for name in files:
                path = "/" + os.path.relpath(os.path.join(root, name), self.stage)
                covered = any(path == s or path.startswith(s + "/") for s in sources)
                self.assertTrue(covered, f"{path} is staged but no COPY takes it")

    def testImageDefaultConfigIsTheSimConfig(self):
        with open(os.path.join(SOURCE_DIR, "config", "container-sim.json")) as f:
            self.assertEqual(self.loadConfig("/etc/vergence/config.json"), json.load(f))
        self.assertTrue(os.path.isfile(self.staged(PREFIX + "/share/vergence/config/container.json")))

    # --- the runtime packages against what the binaries link ---

    def testStagedExecutablesFindAllTheirLibraries(self):
        executables = self.stagedExecutables()
        self.assertIn(self.server, executables)
        for path in executables:
            missing = [name for name, where in lddPaths(path).items() if where is None]
            self.assertEqual(missing, [], path)

    def testRuntimePackagesProvideEveryLinkedLibrary(self):
        listed = self.runtimePackages()
        needed_packages = set()
        for path in self.stagedExecutables():
            resolved = lddPaths(path)
            for soname in neededLibraries(path):
                package = owningPackage(resolved[soname])
                self.assertIsNotNone(package, f"{soname} ({resolved[soname]}) belongs to no package")
                needed_packages.add(package)
                self.assertTrue(package in listed or package in BASE_IMAGE_PACKAGES,
                                f"{os.path.basename(path)} links {soname} from {package}, "
                                "which the runtime stage does not install")
        # And nothing listed is dead weight: each library package is linked by some binary.
        for package in listed:
            if package.startswith("lib"):
                self.assertIn(package, needed_packages, f"{package} is installed but linked by nothing")

    def testCascadeComesFromARuntimePackage(self):
        for name in ("container.json", "container-sim.json"):
            cascade = self.loadConfig(PREFIX + "/share/vergence/config/" + name)["detector"]["cascade"]
            self.assertTrue(os.path.isfile(cascade), cascade)
            self.assertIn(owningPackage(cascade), self.runtimePackages(), cascade)

    # --- the container configs against the real loader ---

    def checkConfig(self, path):
        result = subprocess.run([self.server, "--config", path, "--check-config"], capture_output=True,
                                text=True, timeout=60, cwd=self.stage)
        self.assertEqual(result.returncode, 0, result.stderr)
        return json.loads(result.stdout)

    def testContainerConfigsPassTheLoader(self):
        hardware = self.checkConfig(self.staged(PREFIX + "/share/vergence/config/container.json"))
        self.assertEqual(hardware["servos"]["device"], "/dev/maestro")
        self.assertEqual([hardware["cameras"]["left"], hardware["cameras"]["right"]],
                         ["/dev/video0", "/dev/video2"])
        self.assertEqual([hardware["servos"]["joints"][j]["channel"] for j in ("pan", "tilt", "left", "right")],
                         [0, 1, 2, 3])
        sim = self.checkConfig(self.staged("/etc/vergence/config.json"))
        self.assertEqual(sim["servos"]["device"], "sim")
        for effective in (hardware, sim):
            self.assertEqual(effective["http"]["bind"], "0.0.0.0")
            self.assertEqual(effective["http"]["port"], 8080)

    def testLoaderRefusesAMisspeltKey(self):
        # The check above proves something only if the loader is strict.
        config = self.loadConfig("/etc/vergence/config.json")
        config["servos"]["devcie"] = "sim"
        path = os.path.join(self.folder.name, "misspelt.json")
        with open(path, "w") as f:
            json.dump(config, f)
        result = subprocess.run([self.server, "--config", path, "--check-config"], capture_output=True,
                                text=True, timeout=60)
        self.assertEqual(result.returncode, 2)
        self.assertIn("servos.devcie", result.stderr)

    def testImagePathsOfTheConfigsAreStaged(self):
        sim = self.loadConfig("/etc/vergence/config.json")
        hardware = self.loadConfig(PREFIX + "/share/vergence/config/container.json")
        for config in (sim, hardware):
            web_root = config["http"]["web_root"]
            self.assertTrue(os.path.isfile(self.staged(web_root) + "/index.html"), web_root)
        self.assertTrue(os.path.isfile(self.staged(sim["sim"]["face_image"])))

    def testStagedServerServesHealthDashboardAndStatus(self):
        port = freePort()
        before = self.stagedTree()
        process, _ = self.startStagedServer(port)

        status, body = httpGet(port, "/api/health")
        self.assertEqual(status, 200)
        status, body = httpGet(port, "/api/status")
        self.assertEqual(status, 200)
        self.assertEqual(json.loads(body)["mode"], "geometric")  # the container config's mode
        status, body = httpGet(port, "/")
        self.assertEqual(status, 200)
        with open(self.staged("/usr/local/share/vergence/web/index.html"), "rb") as f:
            self.assertEqual(body, f.read())

        check = self.healthcheck(port)
        self.assertEqual(check.returncode, 0, check.stderr)

        # docker stop sends SIGTERM: the server must leave on its own, and cleanly.
        process.send_signal(signal.SIGTERM)
        self.assertEqual(process.wait(timeout=STOP_TIMEOUT_S), 0)
        self.assertNotEqual(self.healthcheck(port).returncode, 0)
        # compose runs the image with a read-only root: the server must not write into it.
        self.assertEqual(self.stagedTree(), before)

    def testStopDuringStartUpEndsTheServer(self):
        # `docker stop` right after `docker start`: SIGTERM while the server is still starting
        # (its signal mask is in place, so the signal waits for sigwait) must still end it.
        config = reroot(self.loadConfig("/etc/vergence/config.json"), self.stage)
        config_path = os.path.join(self.folder.name, "stop-at-start.json")
        with open(config_path, "w") as f:
            json.dump(config, f)
        process = subprocess.Popen([self.server, "--config", config_path, "--bind", "127.0.0.1",
                                    "--port", str(freePort())], cwd=self.stage,
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.addCleanup(self.stopIfRunning, process)
        deadline = time.monotonic() + START_TIMEOUT_S
        while not sigtermBlocked(process.pid):
            self.assertIsNone(process.poll(), "the server ended before blocking SIGTERM")
            self.assertLess(time.monotonic(), deadline, "SIGTERM never blocked for sigwait")
            time.sleep(0.001)
        process.send_signal(signal.SIGTERM)
        try:
            code = process.wait(timeout=STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            self.fail(f"still running {STOP_TIMEOUT_S} s after a SIGTERM during start-up")
        self.assertEqual(code, 0)


class StagedHardwareConfigTest(StagedFixture):
    """The container's hardware config from the staged root, its devices replaced by stand-ins:
    first none at all (a head that is not plugged in), then the staged vergence-sim-maestro
    on a pty as the Maestro and a video file as both cameras."""

    def hardwareConfig(self, left, right, maestro):
        config = reroot(self.loadConfig(PREFIX + "/share/vergence/config/container.json"), self.stage)
        config["cameras"]["left"], config["cameras"]["right"] = left, right
        config["servos"]["device"] = maestro
        return config

    def startSimMaestro(self, link):
        process = subprocess.Popen([self.staged(PREFIX + "/bin/vergence-sim-maestro"), "--link", link],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.addCleanup(self.stopIfRunning, process)
        deadline = time.monotonic() + START_TIMEOUT_S
        while not os.path.islink(link):
            if process.poll() is not None or time.monotonic() > deadline:
                self.fail("vergence-sim-maestro did not come up: " + process.stderr.read().decode())
            time.sleep(0.05)
        return process

    def testHardwareConfigWithoutAHeadStaysUpAndUnhealthy(self):
        missing = os.path.join(self.folder.name, "absent")
        # Webcams that are not plugged in: device paths (read by V4L2, as /dev/video0 is in
        # the container) that do not exist.
        absent_camera = f"/dev/vergence-test-absent-{os.getpid()}-video"
        config = self.hardwareConfig(absent_camera + "0", absent_camera + "2", missing + "-maestro")
        port = freePort()
        process, _ = self.startStagedServer(port, config, "no-head", healthy=False)
        # The first answers may come before the first attempt to open the devices.
        deadline = time.monotonic() + START_TIMEOUT_S
        while True:
            status, body = httpAnswer(port, "/api/health")
            health = json.loads(body)
            if missing + "-maestro" in " ".join(health["checks"]["servos"]["reasons"]):
                break
            self.assertLess(time.monotonic(), deadline, f"the Maestro's path never named: {health}")
            time.sleep(0.2)
        self.assertEqual(status, 503, health)
        self.assertEqual(health["state"], "down")
        self.assertEqual(health["checks"]["cameras"]["state"], "down")
        self.assertNotEqual(health["checks"]["servos"]["state"], "ok")
        # Unhealthy for Docker, but alive: it serves its status and waits for the devices.
        self.assertNotEqual(self.healthcheck(port).returncode, 0)
        self.assertEqual(httpGet(port, "/api/status")[0], 200)
        self.assertIsNone(process.poll())
        process.send_signal(signal.SIGTERM)
        self.assertEqual(process.wait(timeout=STOP_TIMEOUT_S), 0)

    def testHardwareConfigDrivesAMaestroOnAPty(self):
        link = os.path.join(self.folder.name, "maestro")
        maestro = self.startSimMaestro(link)
        video = os.path.join(SOURCE_DIR, "tests", "data", "Megamind.avi")
        if buildVideoio(Staged.build_dir) == "OFF":
            self.assertVideoFileRefused(self.hardwareConfig(video, video, link), video)
            return
        port = freePort()
        process, (status, body) = self.startStagedServer(port, self.hardwareConfig(video, video, link),
                                                         "pty-maestro")
        self.assertEqual(json.loads(body)["checks"]["servos"]["state"], "ok", body)
        self.assertEqual(self.healthcheck(port).returncode, 0)

        status, body = httpGet(port, "/api/status")
        start = json.loads(body)
        self.assertEqual(start["mode"], "manual")  # container.json starts a real head in manual
        neutral = self.loadConfig(PREFIX + "/share/vergence/config/container.json")["servos"]["joints"]["pan"]
        # The container binds 0.0.0.0, so its configs have a token generated at the first start.
        status, body = httpPost(port, "/api/jog", {"joint": "pan", "delta_deg": 5})
        self.assertEqual(status, 401, body)
        status, body = httpPost(port, "/api/jog", {"joint": "pan", "delta_deg": 5}, token=stateToken(self.stage))
        self.assertEqual(status, 200, body)
        expected = neutral["neutral_qus"] + neutral["direction"] * 5 * neutral["qus_per_degree"]
        deadline = time.monotonic() + START_TIMEOUT_S
        while True:
            pan = json.loads(httpGet(port, "/api/status")[1])["servos"]["pan"]
            if abs(pan["position_qus"] - expected) <= 1:
                break
            self.assertLess(time.monotonic(), deadline, f"pan at {pan}, expected {expected} qus")
            time.sleep(0.1)
        self.assertAlmostEqual(pan["angle_deg"], 5.0, delta=0.05)

        process.send_signal(signal.SIGTERM)
        self.assertEqual(process.wait(timeout=STOP_TIMEOUT_S), 0)
        maestro.send_signal(signal.SIGTERM)
        maestro.wait(timeout=STOP_TIMEOUT_S)
        self.assertFalse(os.path.lexists(link))


    def assertVideoFileRefused(self, config, video):
        """A build without videoio (the lean image's) cannot read a video file: it must say so
        at start, naming the key, rather than run with a camera that never delivers."""
        path = os.path.join(self.folder.name, "video-cameras.json")
        with open(path, "w") as f:
            json.dump(config, f)
        for extra in (["--check-config"], ["--bind", "127.0.0.1", "--port", str(freePort())]):
            result = subprocess.run([self.server, "--config", path, *extra], capture_output=True,
                                    text=True, timeout=60, cwd=self.stage)
            self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
            self.assertIn(f'cameras.left: "{video}"', result.stderr)
            self.assertIn("this build has no videoio", result.stderr)


class HealthcheckScriptTest(unittest.TestCase):
    """docker/healthcheck.sh against stand-in servers: it must say no as well as yes."""

    SCRIPT = os.path.join(SOURCE_DIR, "docker", "healthcheck.sh")

    def serve(self, status):
        class Handler(http.server.BaseHTTPRequestHandler):
            def do_GET(self):  # noqa: N802 (the http.server API)
                code = status if self.path == "/api/health" else 404
                self.send_response(code)
                self.send_header("Content-Length", "0")
                self.end_headers()

            def log_message(self, *args):
                pass

        server = http.server.HTTPServer(("127.0.0.1", 0), Handler)
        thread = threading.Thread(target=server.serve_forever, daemon=True)
        thread.start()
        self.addCleanup(thread.join, 10)
        self.addCleanup(server.server_close)
        self.addCleanup(server.shutdown)
        return server.server_address[1]

    def runScript(self, port):
        environment = dict(os.environ, VERGENCE_PORT=str(port), VERGENCE_HEALTH_TIMEOUT_S="5")
        return subprocess.run(["bash", self.SCRIPT], env=environment, capture_output=True,
                              text=True, timeout=30).returncode

    def testHealthyOn200(self):
        self.assertEqual(self.runScript(self.serve(200)), 0)

    def testUnhealthyOn503(self):
        self.assertNotEqual(self.runScript(self.serve(503)), 0)

    def testUnhealthyWhenNothingListens(self):
        self.assertNotEqual(self.runScript(freePort()), 0)

    def testUnhealthyWhenTheServerNeverAnswers(self):
        listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.addCleanup(listener.close)
        listener.bind(("127.0.0.1", 0))
        listener.listen(1)  # accepts the connection in the kernel, never replies
        environment = dict(os.environ, VERGENCE_PORT=str(listener.getsockname()[1]),
                           VERGENCE_HEALTH_TIMEOUT_S="1")
        result = subprocess.run(["bash", self.SCRIPT], env=environment, capture_output=True,
                                text=True, timeout=30)
        self.assertNotEqual(result.returncode, 0)


if __name__ == "__main__":
    unittest.main()
