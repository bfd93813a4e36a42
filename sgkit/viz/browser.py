"""Driving JupyterLab and Chromium from Python: what the browser tests and the screenshots share.

The widgets (:mod:`sgkit.widgets`) are tested without a browser through their plain
methods, but whether they *render* and *react* in JupyterLab only a browser can tell: the
ipywidgets front end must load, the slider must send its new value to the kernel, and the
kernel's answer must come back to the page. So ``tests/test_jupyterlab_browser.py`` and
``scripts/screenshots.py`` do what a student does: start JupyterLab, open a notebook in
Chromium (headless, through Playwright), run every cell and use a widget.

* :data:`CHROMIUM` and :func:`chromium`: Debian's Chromium (``playwright install`` needs a
  download; the system browser needs none), with WebGL through its software rasteriser so
  that meshcat's 3D canvas draws without a GPU;
* :func:`jupyter_lab`: a private JupyterLab server on a free localhost port, with a token,
  its own settings (no news feed, every cell kept in the page) and no trace left behind;
* :func:`open_notebook`, :func:`run_all_cells`, :func:`cell_output`,
  :func:`press_slider` and friends: the few moves a student makes in a notebook;
* :func:`open_offline`: an HTML file opened with the network refused.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu",
                  "--disable-background-networking", "--disable-component-update",
                  "--enable-unsafe-swiftshader"]
MISSING_CHROMIUM = "needs Debian's chromium at /usr/bin/chromium (apt-get install chromium)"

# JupyterLab's user settings for the server: no news or update checks (offline, and no
# pop-up over the page), and every cell kept in the page rather than only those scrolled
# into view, so that all prompts and outputs can be read.
LAB_SETTINGS = {
    "@jupyterlab/apputils-extension/notification": {"fetchNews": "false",
                                                    "checkForUpdates": False},
    "@jupyterlab/notebook-extension/tracker": {"windowingMode": "none"},
}
DONE_PROMPT = re.compile(r"^\[\d+\]:$")


@contextmanager
def chromium(viewport: dict[str, int] | None = None) -> Iterator:
    """A new page of headless Chromium (Playwright's ``Page``), closed on leaving."""
    from playwright.sync_api import sync_playwright

    if not CHROMIUM.exists():
        raise RuntimeError(MISSING_CHROMIUM)
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=str(CHROMIUM),
                                             args=CHROMIUM_FLAGS)
        try:
            yield browser.new_page(viewport=viewport or {"width": 1400, "height": 900})
        finally:
            browser.close()


@dataclass
class Lab:
    """A running JupyterLab server: its address, its token and the folder it serves."""

    url: str
    token: str
    root: Path

    def notebook_url(self, name: str) -> str:
        return f"{self.url}/lab/tree/{urllib.parse.quote(name)}?token={self.token}"

    def api(self, endpoint: str):
        """The JSON the server's REST API returns for ``endpoint`` (e.g. ``"status"``)."""
        with urllib.request.urlopen(f"{self.url}/api/{endpoint}?token={self.token}",
                                    timeout=5) as reply:
            return json.load(reply)

    def answers(self) -> bool:
        """True once the server accepts the token (its REST API answers)."""
        try:
            self.api("status")
            return True
        except (urllib.error.URLError, OSError):
            return False

    def kernel_state(self, name: str) -> str | None:
        """The execution state (``"idle"``, ``"busy"``, ``"starting"``) of the kernel of
        notebook ``name``, or None while it has none."""
        for session in self.api("sessions"):
            if session.get("path") == name and session.get("kernel"):
                return session["kernel"].get("execution_state")
        return None


def free_port() -> int:
    """A localhost port nothing listens on now (the OS picks it)."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def write_lab_settings(folder: Path) -> None:
    for plugin, values in LAB_SETTINGS.items():
        path = folder / f"{plugin}.jupyterlab-settings"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(values), encoding="utf-8")


@contextmanager
def jupyter_lab(root: Path, timeout: float = 90.0) -> Iterator[Lab]:
    """JupyterLab serving ``root``, started for the ``with`` block and stopped after it.

    Its configuration, runtime files, settings and workspaces live in a temporary folder,
    so the server neither reads the user's JupyterLab setup nor writes into it; notebooks
    it runs are saved only if the page saves them, inside ``root``. The server is stopped
    however the block ends, its kernels with it.
    """
    with tempfile.TemporaryDirectory(prefix="sgkit-lab-") as folder:
        home = Path(folder)
        write_lab_settings(home / "settings")
        lab = Lab(f"http://127.0.0.1:{free_port()}", secrets.token_hex(16),
                  Path(root).resolve())
        env = {**os.environ, "JUPYTER_CONFIG_DIR": str(home / "config"),
               "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
               "IPYTHONDIR": str(home / "ipython")}
        command = [sys.executable, "-m", "jupyterlab", "--no-browser",
                   "--ip=127.0.0.1", f"--port={lab.url.rsplit(':', 1)[1]}",
                   "--port-retries=0", f"--IdentityProvider.token={lab.token}",
                   f"--ServerApp.root_dir={lab.root}",
                   f"--LabApp.user_settings_dir={home / 'settings'}",
                   f"--LabApp.workspaces_dir={home / 'workspaces'}",
                   "--LabApp.news_url=", "--LabApp.extension_manager=readonly",
                   "--ServerApp.terminals_enabled=False",
                   "--allow-root"]          # CI containers run as root; Lab refuses by default
        log_path = home / "lab.log"
        with open(log_path, "wb") as log:
            server = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                                      cwd=lab.root, start_new_session=True)
        try:
            wait_until_answering(lab, server, log_path, timeout)
            yield lab
        finally:
            stop(server)


def wait_until_answering(lab: Lab, server: subprocess.Popen, log_path: Path,
                         timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while not lab.answers():
        if server.poll() is not None or time.monotonic() > deadline:
            tail = log_path.read_text(errors="replace")[-2000:]
            state = f"exited with {server.returncode}" if server.poll() is not None \
                else f"did not answer within {timeout:.0f} s"
            raise RuntimeError(f"JupyterLab {state}; its log ends:\n{tail}")
        time.sleep(0.25)


def stop(server: subprocess.Popen, grace: float = 15.0) -> None:
    """Stop the server as ``kill`` would (on SIGTERM it shuts its kernels down first), by
    force if it hangs.

    The server runs in a process group of its own, so the signal reaches only it and what
    it started.
    """
    if server.poll() is not None:
        return
    os.killpg(server.pid, signal.SIGTERM)
    try:
        server.wait(grace)
    except subprocess.TimeoutExpired:
        os.killpg(server.pid, signal.SIGKILL)
        server.wait()


def open_notebook(page, lab: Lab, name: str, timeout: float = 90.0) -> None:
    """Open ``name`` (relative to the server's root) and wait until its cells are on the
    page and its kernel is idle."""
    page.goto(lab.notebook_url(name))
    page.locator(".jp-Notebook .jp-CodeCell .jp-InputPrompt").first.wait_for(
        timeout=timeout * 1000)
    wait_until_idle(page, lab, name, timeout)


def wait_until_idle(page, lab: Lab, name: str, timeout: float = 60.0) -> None:
    """Wait until the kernel of notebook ``name`` has started and is doing nothing: what
    the page asked of it (a slider moved, a button pressed) has been answered."""
    deadline = time.monotonic() + timeout
    while lab.kernel_state(name) != "idle":
        if time.monotonic() > deadline:
            raise TimeoutError(f"the kernel of {name} was still busy after {timeout:.0f} s")
        page.wait_for_timeout(250)


def hide_left_sidebar(page) -> None:
    """Fold away Lab's file browser (as clicking its open tab does), leaving the notebook
    the page's full width."""
    page.locator(".jp-SideBar.jp-mod-left .lm-TabBar-tab.lm-mod-current").click()
    page.locator(".jp-SideBar.jp-mod-left .lm-TabBar-tab.lm-mod-current").wait_for(
        state="detached")


def run_all_cells(page, timeout: float = 300.0) -> list[str]:
    """Run > Run All Cells, and wait until the run has ended; returns the code cells'
    prompts.

    Lab marks queued and running cells ``[*]:`` and stops the queue at a cell that
    raises, so the run has ended once no prompt is ``[*]:`` and the prompts have changed
    (every run numbers the cells it runs afresh); it has succeeded only if then every
    prompt shows an execution count (:func:`failed_cells`).
    """
    prompts = ".jp-CodeCell .jp-InputPrompt"
    before = page.locator(prompts).all_text_contents()
    page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
    page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
    page.wait_for_function(
        "([selector, before]) => { const now = [...document.querySelectorAll(selector)]"
        ".map(p => p.textContent); return !now.some(p => p.trim() === '[*]:') &&"
        " now.join() !== before.join(); }", arg=[prompts, before], timeout=timeout * 1000)
    return [prompt.strip() for prompt in page.locator(prompts).all_text_contents()]


def failed_cells(prompts: list[str]) -> list[int]:
    """The positions (from 0) of the code cells that did not run to the end."""
    return [k for k, prompt in enumerate(prompts) if not DONE_PROMPT.match(prompt)]


def code_cell(page, text: str):
    """The code cell whose source contains ``text`` (a Playwright ``Locator``)."""
    return page.locator(".jp-CodeCell").filter(
        has=page.locator(".jp-InputArea", has_text=text)).first


def cell_output(page, text: str):
    """The output area of the code cell whose source contains ``text`` (where a widget
    shows itself)."""
    return code_cell(page, text).locator(".jp-Cell-outputArea")


def press_slider(slider, key: str = "ArrowRight", times: int = 1) -> None:
    """Move an ipywidgets slider (a ``.widget-slider`` locator) by the keyboard, as a user
    would: focus its handle and press ``key``."""
    handle = slider.locator(".noUi-handle").first
    handle.focus()
    for _ in range(times):
        handle.press(key)


def images_loaded(locator, timeout: float = 20.0) -> None:
    """Wait until every image inside ``locator`` (e.g. a widget's matplotlib figure) has
    arrived and been decoded, so that a screenshot shows it."""
    locator.page.wait_for_function(
        "el => [...el.querySelectorAll('img')].every(i => i.complete && i.naturalWidth > 0)",
        arg=locator.element_handle(), timeout=timeout * 1000)


def open_offline(page, path: Path) -> list[str]:
    """Open an HTML file with every request to anywhere but the file system refused.

    Returns the list the refused addresses are added to: empty if the page is truly
    self-contained, as :func:`sgkit.viz.scene3d.static_html` pages must be.
    """
    refused: list[str] = []

    def route(request_route) -> None:
        if request_route.request.url.startswith("file:"):
            request_route.continue_()
        else:
            refused.append(request_route.request.url)
            request_route.abort()

    page.route("**/*", route)
    page.goto(Path(path).resolve().as_uri())
    return refused
