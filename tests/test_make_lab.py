"""``make lab`` serves JupyterLab, as root and as a normal user (slow: the server takes up
to a minute each).

The test runs the Makefile's own ``lab`` recipe, read from the Makefile, with the shared
virtualenv (running ``make`` itself could rebuild it): ``$(LAB_FLAGS)`` is what the
Makefile computes (``--allow-root`` for root), and only the options a test needs are
added (no browser, a free port, no token). It polls ``/api/status`` and then opens
``/lab``. Run as root, the second test also serves as user ``nobody`` (``setpriv``), with a
home folder of its own, as a student's account on a shared machine would.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import signal
import socket
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
MAKEFILE = (ROOT / "Makefile").read_text()
START_CAP = 180.0              # seconds for the server to answer, on a busy machine
NOBODY = 65534                 # the uid and gid of Debian's user and group "nobody"


def lab_command(root: bool) -> list[str]:
    """The ``lab`` target's recipe with ``$(LAB_FLAGS)`` expanded as make expands it for root
    (``root``) or for any other user."""
    recipe = re.search(r"^lab:.*\n\t(.+)$", MAKEFILE, re.M).group(1)
    assert "--allow-root" in re.search(r"^LAB_FLAGS :?= (.+)$", MAKEFILE, re.M).group(1)
    return shlex.split(recipe.replace("$(LAB_FLAGS)", "--allow-root" if root else ""))


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def get(url: str) -> tuple[int, str]:
    with urllib.request.urlopen(url, timeout=10) as answer:
        return answer.status, answer.read().decode()


def serve(command: list[str], run_as: list[str] = (), env: dict | None = None) -> None:
    """Start ``command`` (prefixed by ``run_as``), wait for it to answer, open ``/lab``."""
    if not (ROOT / command[0]).is_file():
        pytest.skip("no .venv: make lab creates it")
    port = free_port()
    server = subprocess.Popen([*run_as, *command, "--no-browser", f"--port={port}",
                               "--ServerApp.token=", "--ServerApp.port_retries=0"],
                              cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              start_new_session=True, env=env)
    try:
        deadline = time.monotonic() + START_CAP
        while True:
            assert server.poll() is None, server.stderr.read().decode()[-2000:]
            try:
                status, body = get(f"http://127.0.0.1:{port}/api/status")
                break
            except OSError:
                assert time.monotonic() < deadline, "JupyterLab did not answer"
                time.sleep(1)
        assert status == 200 and "started" in json.loads(body)
        status, page = get(f"http://127.0.0.1:{port}/lab")
        assert status == 200 and "<title>JupyterLab</title>" in page
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=60)


@pytest.mark.slow
def test_make_lab_serves_jupyterlab():
    serve(lab_command(root=os.geteuid() == 0))


@pytest.mark.slow
def test_make_lab_serves_jupyterlab_as_a_normal_user():
    if os.geteuid() != 0:
        pytest.skip("not root: the test above already ran as a normal user")
    with tempfile.TemporaryDirectory() as folder:      # outside pytest's root-only folder
        Path(folder).chmod(0o755)
        home = Path(folder) / "student"
        home.mkdir()
        os.chown(home, NOBODY, NOBODY)
        env = {name: value for name, value in os.environ.items()
               if not name.startswith(("JUPYTER_", "XDG_"))}
        as_nobody = ["setpriv", f"--reuid={NOBODY}", f"--regid={NOBODY}", "--clear-groups", "--"]
        python = ROOT / ".venv" / "bin" / "python"
        # (through a shell, as the server starts its kernels: here setpriv's own direct
        # start of that interpreter succeeded where every later one was refused)
        if subprocess.run([*as_nobody, "sh", "-c", f"exec '{python}' -c pass"], cwd=ROOT,
                          stderr=subprocess.DEVNULL).returncode:
            pytest.skip(f"{python.resolve()} (the interpreter the virtualenv was made from) is "
                        "not readable by other users: a normal user makes a virtualenv of "
                        "their own")
        serve(lab_command(root=False), as_nobody, {**env, "HOME": str(home)})
