"""Ctrl-C during a long call, and the installed package."""
import os
import signal
import subprocess
import sys
import time

CHILD = """
import repmon, sys
try:
    repmon.run({"study": "pd-temperature", "runs_per_class": 400}, out=sys.argv[1],
               base_dir=sys.argv[2], threads=1)
    print("finished")
except KeyboardInterrupt:
    print("interrupted")
"""


def test_ctrl_c_interrupts_a_run_cleanly(tmp_path, source_dir):
    out = tmp_path / "out"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(out), source_dir + "/configs"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(2.0)
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=120)
    assert stdout.strip() == "interrupted", stderr
    assert not out.exists(), "an interrupted run leaves no output folder"


def test_the_installed_package_imports(tmp_path):
    build = os.environ["REPMON_BUILD_DIR"]
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    found = list(prefix.glob("lib/python3*/dist-packages/repmon/__init__.py"))
    assert len(found) == 1
    env = dict(os.environ, PYTHONPATH=str(found[0].parent.parent))
    r = subprocess.run([sys.executable, "-c",
                        "import repmon, numpy; print(repmon.__file__); "
                        "print(repmon.density(numpy.arange(50.0)).sample_count)"],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert str(prefix) in r.stdout and r.stdout.strip().endswith("50")
