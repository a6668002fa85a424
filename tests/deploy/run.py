# Runs one deploy test module for ctest: exit 0 all passed, 1 a failure, 77 something skipped.
"""Usage: run.py MODULE [ARG ...]. The arguments after the module name are left in
sys.argv for the module (the server binary, the build folder). A test that needs a missing
tool calls skipTest; this runner turns that into ctest's SKIP_RETURN_CODE so that ctest
reports "Skipped" instead of a pass."""
import importlib
import os
import sys
import unittest

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def main():
    name = sys.argv[1]
    sys.argv = [name] + sys.argv[2:]
    module = importlib.import_module(name)
    suite = unittest.defaultTestLoader.loadTestsFromModule(module)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    if not result.wasSuccessful():
        return 1
    if result.skipped:
        return 77
    return 0


if __name__ == "__main__":
    sys.exit(main())
