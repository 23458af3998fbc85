#!/usr/bin/env python3
"""Runs unittest modules of tests/python and maps the outcome to ctest's exit codes.

Usage: run.py MODULE [MODULE...]   (e.g. run.py test_roundtrip)
Exit status: 0 passed, 1 a test failed or errored, 77 skipped (grpc or numpy missing, or every
test of the modules skipped itself), as ctest's SKIP_RETURN_CODE.
"""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def main(names):
    try:
        import grpc  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        print(f"skip: {e} (install python3-grpcio python3-protobuf python3-numpy)")
        return 77
    suite = unittest.defaultTestLoader.loadTestsFromNames(names)
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    if not result.wasSuccessful():
        return 1
    if result.testsRun and len(result.skipped) == result.testsRun:
        print("skip: every test skipped itself: " +
              "; ".join(sorted({reason for _, reason in result.skipped})))
        return 77
    print(f"{result.testsRun - len(result.skipped)} passed, 0 failed, "
          f"{len(result.skipped)} skipped")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
