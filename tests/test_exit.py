"""How ``python -m sailsim`` ends a finished command (``sailsim.__main__._finish``): at once,
without the interpreter's teardown of its modules, but only once nothing else can still be
working, and never with output left in a buffer."""

from __future__ import annotations

import subprocess
import sys

_WITH_THREAD = """
import pathlib, sys, threading, time
marker = pathlib.Path(sys.argv[1])

def work():  # a non-daemon thread the interpreter would join before it exits
    time.sleep(1.0)
    marker.write_text("done")

threading.Thread(target=work).start()
sys.argv = ["sailsim", "config", "show", "paper-validation"]
from sailsim.__main__ import main
main()
"""


def test_a_live_non_daemon_thread_is_joined_before_the_exit(tmp_path):
    """Reference: the interpreter's own exit joins non-daemon threads; the fast exit must not
    cut one short (its file would be missing)."""
    marker = tmp_path / "marker"
    r = subprocess.run(
        [sys.executable, "-c", _WITH_THREAD, str(marker)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert marker.read_text() == "done"


def _sailsim(*args, **kwargs) -> subprocess.CompletedProcess:
    """``python -m sailsim ARGS`` in a fresh interpreter, text mode, 120 s at most."""
    return subprocess.run(
        [sys.executable, "-m", "sailsim", *args], text=True, timeout=120, **kwargs
    )


def test_the_whole_output_reaches_a_file_and_the_status_is_kept(tmp_path):
    """The printed configuration arrives whole through a block-buffered file (its last
    section is there), and an error's status survives the fast exit."""
    out = tmp_path / "show.toml"
    with out.open("w") as f:
        r = _sailsim("config", "show", "paper-validation", stdout=f, stderr=subprocess.PIPE)
    assert r.returncode == 0, r.stderr
    text = out.read_text()
    reference = _sailsim("config", "show", "paper-validation", capture_output=True).stdout
    assert text == reference and len(text) > 100
    bad = _sailsim("modes", "--preset", "no-such-preset", capture_output=True)
    assert bad.returncode == 2 and bad.stderr.startswith("error:"), bad.stderr


def test_a_full_disk_on_the_standard_output_is_an_error(tmp_path):
    """Writing to /dev/full fails at the flush: one error line and a non-zero status, not a
    silent 0."""
    with open("/dev/full", "w") as full:
        r = _sailsim("config", "show", "paper-validation", stdout=full, stderr=subprocess.PIPE)
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().count("\n") == 0 and "No space left" in r.stderr, r.stderr
