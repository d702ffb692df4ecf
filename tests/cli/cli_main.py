"""The command line shared by the CLI test scripts (test_cli.py, test_cli_analyze.py):
  SCRIPT RWTACHO_BINARY [TestClass.test_name ...]   run the named tests (default: all)
  SCRIPT --list                                     one test id per line, for CMake
The binary's path is set as the calling module's RWTACHO before any test runs."""
import os
import sys
import unittest


def test_ids(classes):
    loader = unittest.TestLoader()
    return ["%s.%s" % (cls.__name__, name) for cls in classes for name in loader.getTestCaseNames(cls)]


def main(module_name, classes):
    module = sys.modules[module_name]
    if len(sys.argv) == 2 and sys.argv[1] == "--list":
        print("\n".join(test_ids(classes)))
        sys.exit(0)
    if len(sys.argv) < 2:
        sys.exit(module.__doc__)
    module.RWTACHO = os.path.abspath(sys.argv[1])
    names = sys.argv[2:] or test_ids(classes)
    suite = unittest.TestLoader().loadTestsFromNames(names, module)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    sys.exit(0 if result.wasSuccessful() else 1)
