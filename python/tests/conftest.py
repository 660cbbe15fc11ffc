"""Shared fixtures: the repmon program the bindings are compared with, and the source tree."""
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    exe = os.environ["REPMON_EXE"]

    def run(*args, cwd=None):
        r = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, cwd=cwd)
        assert r.returncode == 0, r.stderr
        return r.stdout

    return run


@pytest.fixture(scope="session")
def source_dir():
    return os.environ["REPMON_SOURCE_DIR"]
