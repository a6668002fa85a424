# The Makefile a new user meets: `make help` lists every target, `make run` builds only the server.
import os
import re
import subprocess
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))


def make(*args):
    return subprocess.run(["make", "--no-print-directory", "-C", SOURCE_DIR, *args], capture_output=True,
                          text=True, timeout=60, check=True).stdout


def makefileTargets():
    with open(os.path.join(SOURCE_DIR, "Makefile")) as f:
        text = f.read()
    phony = set()
    for line in re.findall(r"^\.PHONY:(.*)$", text, re.M):
        phony.update(line.split())
    defined = set(re.findall(r"^([a-z][a-z0-9-]*):", text, re.M))
    return phony, defined


class MakefileTest(unittest.TestCase):
    def testHelpListsEveryTargetAndOnlyRealOnes(self):
        listed = [line.split()[0] for line in make("help").splitlines() if line.startswith("  ")]
        phony, defined = makefileTargets()
        self.assertEqual(len(listed), len(set(listed)))
        for target in listed:
            self.assertIn(target, defined, f"make help lists {target}, which the Makefile does not define")
        for target in phony:
            self.assertIn(target, listed, f"{target} is a target but make help does not list it (add a ## comment)")
        for target in ("run", "test", "bench", "clean", "help"):
            self.assertIn(target, listed)

    def testPlainMakeOnlyPrintsHelp(self):
        # `make` with no target must not start a build that takes minutes by surprise.
        self.assertEqual(make("-n").strip().splitlines()[:1], make("-n", "help").strip().splitlines()[:1])

    def testRunBuildsOnlyTheServer(self):
        commands = make("-n", "run").splitlines()
        builds = [c for c in commands if "cmake --build" in c]
        self.assertEqual(len(builds), 1, commands)
        self.assertIn("--target vergence-server", builds[0])
        self.assertTrue(any("install-deps.sh --build-only" in c for c in commands), commands)
        self.assertTrue(commands[-1].split()[0].endswith("/vergence-server"), commands[-1])


if __name__ == "__main__":
    unittest.main()
