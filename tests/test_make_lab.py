"""``make lab`` serves JupyterLab, as root too (slow: the server takes up to a minute).

The test runs the Makefile's own ``lab`` recipe, read from the Makefile, with the shared
virtualenv (running ``make`` itself could rebuild it): ``$(LAB_FLAGS)`` is what the
Makefile computes (``--allow-root`` for root), and only the options a test needs are
added (no browser, a free port, no token). It polls ``/api/status`` and then opens
``/lab``.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import signal
import socket
import subprocess
import time
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
MAKEFILE = (ROOT / "Makefile").read_text()
START_CAP = 180.0              # seconds for the server to answer, on a busy machine


def lab_command() -> list[str]:
    """The ``lab`` target's recipe with ``$(LAB_FLAGS)`` expanded as make expands it."""
    recipe = re.search(r"^lab:.*\n\t(.+)$", MAKEFILE, re.M).group(1)
    assert "--allow-root" in re.search(r"^LAB_FLAGS :?= (.+)$", MAKEFILE, re.M).group(1)
    flags = "--allow-root" if os.geteuid() == 0 else ""
    return shlex.split(recipe.replace("$(LAB_FLAGS)", flags))


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def get(url: str) -> tuple[int, str]:
    with urllib.request.urlopen(url, timeout=10) as answer:
        return answer.status, answer.read().decode()


@pytest.mark.slow
def test_make_lab_serves_jupyterlab():
    command = lab_command()
    if not (ROOT / command[0]).is_file():
        pytest.skip("no .venv: make lab creates it")
    port = free_port()
    server = subprocess.Popen([*command, "--no-browser", f"--port={port}",
                               "--ServerApp.token=", "--ServerApp.port_retries=0"],
                              cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              start_new_session=True)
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
