# docker/Dockerfile as text: the build stage uses the project's scripts, the runtime stage is lean,
# and one build argument (VERGENCE_VIDEOIO, OFF by default) adds OpenCV's videoio to both.
import json
import os
import re
import subprocess
import unittest

import dockerfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))

# What the build needs from the context; it must not be in .dockerignore.
NEEDED_IN_CONTEXT = ["CMakeLists.txt", "server", "include", "web", "config", "scripts",
                     "docker/stage-install.sh", "docker/healthcheck.sh", "tests/CMakeLists.txt",
                     "tests/data/astronaut-head.png", "bench/CMakeLists.txt"]


def read(path):
    with open(os.path.join(SOURCE_DIR, path)) as f:
        return f.read()


class DockerfileTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.stages = dockerfile.parseDockerfile(read("docker/Dockerfile"))
        cls.build = cls.stages[0]
        cls.runtime = cls.stages[-1]

    def testTwoStagesOnDebian12(self):
        self.assertEqual(len(self.stages), 2)
        self.assertEqual((self.build.base, self.build.name), ("debian:bookworm", "build"))
        self.assertIn(self.runtime.base, ("debian:bookworm", "debian:bookworm-slim"))

    def testBuildStageInstallsWithTheProjectScriptOnly(self):
        runs = [r.args for r in self.build.all("RUN")]
        script_runs = [r for r in runs if "install-deps.sh" in r]
        self.assertEqual(len(script_runs), 1)
        self.assertRegex(script_runs[0], r"^bash scripts/install-deps\.sh --build-only(\s|$)")
        # No package comes from anywhere else: what CI proves is what the image builds with.
        for run in runs:
            for command in re.split(r"&&|;|\|\|", run):
                program = command.split()[0] if command.split() else ""
                self.assertNotIn(program, ("apt", "apt-get", "dpkg", "pip", "pip3", "npm", "curl", "wget"), run)
        # The script is in the context before it runs, and it knows --build-only.
        first_copy = self.build.all("COPY")[0]
        self.assertEqual(dockerfile.copyFlags(first_copy)[1], ["scripts/install-deps.sh"])
        self.assertIn('"--build-only"', read("scripts/install-deps.sh"))

    def testBuildStageBuildsWithWarningsAsErrorsAndStages(self):
        runs = " ".join(r.args for r in self.build.all("RUN"))
        self.assertIn("-DVERGENCE_WERROR=ON", runs)
        self.assertIn("cmake --build /build", runs)
        self.assertIn("bash docker/stage-install.sh /build /stage", runs)

    def testVideoioIsOneBuildArgumentOffByDefault(self):
        # Both stages follow the one ARG: the build's CMake option and the runtime's package.
        self.assertEqual(self.build.args, {"VERGENCE_VIDEOIO": "OFF"})
        self.assertEqual(self.runtime.args, {"VERGENCE_VIDEOIO": "OFF"})
        runs = " ".join(r.args for r in self.build.all("RUN"))
        self.assertIn('-DVERGENCE_WITH_VIDEOIO="$VERGENCE_VIDEOIO"', runs)
        # Anything but ON and OFF stops the build: CMake and the runtime's test would disagree.
        self.assertRegex(runs, r'case "\$VERGENCE_VIDEOIO" in ON\|OFF\) ;; \*\).*exit 1')
        labels = [label.args for label in self.runtime.all("LABEL")]
        self.assertIn('org.vergence.videoio="$VERGENCE_VIDEOIO"', labels)
        # Developer builds and the test suite keep videoio; only the image leaves it out.
        self.assertRegex(read("CMakeLists.txt"), r'option\(VERGENCE_WITH_VIDEOIO "[^"]*" ON\)')

    def testTheLeanImageHasNoVideoioAndTheOtherOnlyAddsIt(self):
        lean = self.runtimePackages("OFF")
        full = self.runtimePackages("ON")
        self.assertEqual(lean, self.runtimePackages())  # the default is the lean one
        for package in lean:
            self.assertNotIn("videoio", package)
            self.assertNotIn("imgcodecs", package)
        self.assertEqual(sorted(set(full) - set(lean)), ["libopencv-videoio406"])
        self.assertEqual(set(lean) - set(full), set())

    def testRuntimeInstallsNoDevelopmentPackages(self):
        for variant in ("OFF", "ON"):
            packages = self.runtimePackages(variant)
            self.assertTrue(packages)
            for package in packages:
                self.assertFalse(package.endswith("-dev"), package)
                self.assertNotIn(package, ("build-essential", "cmake", "g++", "gcc"))
            self.assertIn("opencv-data", packages)  # the Haar cascades
        self.assertIn("--no-install-recommends", " ".join(r.args for r in self.runtime.all("RUN")))

    def testRuntimePackagesAreThisDebiansNames(self):
        # The build machine has the -dev packages, which depend on exactly these runtime ones.
        for package in self.runtimePackages("ON"):
            status = subprocess.run(["dpkg-query", "-W", "-f=${Status}", package],
                                    capture_output=True, text=True, timeout=30)
            self.assertIn("install ok installed", status.stdout, package)

    def testRuntimeCopiesOnlyFromTheStagedRoot(self):
        for copy in self.runtime.all("COPY"):
            flags, sources, destination = dockerfile.copyFlags(copy)
            self.assertEqual(flags.get("from"), "build", copy.args)
            for source in sources:
                self.assertTrue(source.startswith("/stage/"), source)
                self.assertEqual(source[len("/stage"):], destination)

    def testRunsAsANonRootUserInVideoAndDialout(self):
        users = self.runtime.all("USER")
        self.assertEqual(len(users), 1)
        self.assertNotIn(users[0].args, ("root", "0"))
        useradd = [r.args for r in self.runtime.all("RUN") if "useradd" in r.args]
        self.assertEqual(len(useradd), 1)
        self.assertRegex(useradd[0], r"--groups video,dialout\b")
        self.assertRegex(useradd[0], rf"\b{re.escape(users[0].args)}$")

    def testStateDirIsAVolumeTheUserOwns(self):
        # The configs' state.dir is the image's one volume, made before the user needs it and
        # owned by that user (a new named volume takes the folder's owner and mode).
        self.assertEqual([v.words() for v in self.runtime.all("VOLUME")], [["/var/lib/vergence"]])
        user = self.runtime.all("USER")[0].args
        made = [r.args for r in self.runtime.all("RUN") if "/var/lib/vergence" in r.args]
        self.assertEqual(len(made), 1)
        self.assertRegex(made[0], rf"install -d -o {user} -g {user} -m 7[0-5]0 /var/lib/vergence")
        for name in ("container.json", "container-sim.json"):
            with open(os.path.join(SOURCE_DIR, "config", name)) as f:
                self.assertEqual(json.load(f)["state"]["dir"], "/var/lib/vergence", name)

    def testExposesAndBindsAllInterfacesInside(self):
        self.assertEqual([e.args for e in self.runtime.all("EXPOSE")], ["8080"])
        entrypoint = self.runtime.all("ENTRYPOINT")[-1].words()
        self.assertEqual(entrypoint[0], "/usr/local/bin/vergence-server")
        self.assertEqual(entrypoint[entrypoint.index("--bind") + 1], "0.0.0.0")
        self.assertEqual(entrypoint[entrypoint.index("--port") + 1], "8080")
        command = self.runtime.all("CMD")[-1].words()
        self.assertEqual(command, ["--config", "/etc/vergence/config.json"])

    def testHealthCheckRunsTheStagedScript(self):
        checks = self.runtime.all("HEALTHCHECK")
        self.assertEqual(len(checks), 1)
        _, _, command = checks[0].args.partition("CMD")
        self.assertEqual(dockerfile.Instruction("CMD", command).words(), ["/usr/local/bin/vergence-healthcheck"])
        self.assertIn("/api/health", read("docker/healthcheck.sh"))
        self.assertIn('"${source_dir}/docker/healthcheck.sh" "${stage}${prefix}/bin/vergence-healthcheck"',
                      read("docker/stage-install.sh"))

    def testContextHoldsWhatTheBuildNeeds(self):
        ignore = dockerfile.DockerIgnore(read(".dockerignore"))
        for path in NEEDED_IN_CONTEXT:
            self.assertTrue(os.path.exists(os.path.join(SOURCE_DIR, path)), path)
            self.assertFalse(ignore.excludes(path), path)
            for root, _, files in os.walk(os.path.join(SOURCE_DIR, path)):
                for name in files:
                    relative = os.path.relpath(os.path.join(root, name), SOURCE_DIR)
                    self.assertFalse(ignore.excludes(relative), relative)

    def testContextLeavesBuildTreesOut(self):
        ignore = dockerfile.DockerIgnore(read(".dockerignore"))
        for path in ["build/CMakeCache.txt", "build-asan/unit_tests", "build-deploy/x/y.o",
                     ".git/HEAD", "tests/browser/node_modules/playwright-core/package.json"]:
            self.assertTrue(ignore.excludes(path), path)

    def testDockerIgnoreMatcherFollowsDockerRules(self):
        ignore = dockerfile.DockerIgnore("build*\n*.log\n!keep.log\n**/tmp\n")
        self.assertTrue(ignore.excludes("build-x/a"))
        self.assertFalse(ignore.excludes("src/build-x"))  # patterns anchor at the root
        self.assertTrue(ignore.excludes("a.log"))
        self.assertFalse(ignore.excludes("keep.log"))
        self.assertFalse(ignore.excludes("sub/a.log"))  # * does not cross /
        self.assertTrue(ignore.excludes("deep/er/tmp/x"))

    def runtimePackages(self, videoio=None):
        """What the runtime stage installs with VERGENCE_VIDEOIO=videoio (None: its default)."""
        values = self.runtime.argValues(**({} if videoio is None else {"VERGENCE_VIDEOIO": videoio}))
        packages = []
        for run in self.runtime.all("RUN"):
            packages += dockerfile.aptInstallPackages(run.args, values)
        return packages


if __name__ == "__main__":
    unittest.main()
