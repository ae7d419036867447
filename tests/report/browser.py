"""A minimal headless-Chromium driver over the DevTools protocol on a pipe (no extra package).

Chromium started with ``--remote-debugging-pipe`` reads protocol commands (JSON, NUL-terminated)
on file descriptor 3 and writes replies and events on descriptor 4.  :func:`inspect_page` opens
one page from ``file://`` and returns what a reader would notice: console errors and uncaught
exceptions, failed resource loads, images that did not render, every link and the element ids.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

CANDIDATES = ("chromium", "chromium-headless-shell", "chromium-browser", "google-chrome",
              "headless_shell")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-extensions", "--remote-debugging-pipe"]

_PROBE = """JSON.stringify({
  images: Array.from(document.images).map(i => ({src: i.getAttribute('src').slice(0, 60),
           ok: i.complete && i.naturalWidth > 0, alt: i.alt})),
  links: Array.from(document.querySelectorAll('a[href]')).map(a => ({
           raw: a.getAttribute('href'), href: a.href})),
  ids: Array.from(document.querySelectorAll('[id]')).map(e => e.id),
  title: document.title,
  width: document.documentElement.scrollWidth, viewport: window.innerWidth})"""


def find_chromium() -> str | None:
    """Path of a Chromium binary (``$CHROMIUM`` first), or None."""
    env = os.environ.get("CHROMIUM")
    if env and shutil.which(env):
        return shutil.which(env)
    for name in CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    """One headless Chromium process driven over the pipe."""

    def __init__(self, binary: str) -> None:
        self.profile = tempfile.mkdtemp(prefix="smartrotor-chromium-")
        cmd_r, self._cmd_w = os.pipe()
        self._out_r, out_w = os.pipe()

        def _fds() -> None:
            os.dup2(cmd_r, 3)
            os.dup2(out_w, 4)

        self.proc = subprocess.Popen(
            [binary, *FLAGS, f"--user-data-dir={self.profile}", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            preexec_fn=_fds, pass_fds=(3, 4), close_fds=True)
        os.close(cmd_r)
        os.close(out_w)
        self._buf = b""
        self._id = 0
        self.events: list[dict[str, Any]] = []

    def _read(self, timeout: float) -> dict[str, Any] | None:
        import select

        deadline = time.monotonic() + timeout
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            ready, _, _ = select.select([self._out_r], [], [], left)
            if not ready:
                return None
            chunk = os.read(self._out_r, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the DevTools pipe")
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method: str, params: dict | None = None, session: str | None = None,
             timeout: float = 30.0) -> dict[str, Any]:
        """Send a command and return its result (events seen meanwhile go to ``events``)."""
        self._id += 1
        msg: dict[str, Any] = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._cmd_w, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._read(max(deadline - time.monotonic(), 0.0))
            if reply is None:
                raise TimeoutError(f"no reply to {method}")
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_event(self, method: str, session: str, timeout: float = 30.0) -> bool:
        """Wait until ``method`` arrives for ``session`` (True) or the timeout (False)."""
        deadline = time.monotonic() + timeout
        if any(e.get("method") == method and e.get("sessionId") == session for e in self.events):
            return True
        while time.monotonic() < deadline:
            ev = self._read(max(deadline - time.monotonic(), 0.0))
            if ev is None:
                return False
            self.events.append(ev)
            if ev.get("method") == method and ev.get("sessionId") == session:
                return True
        return False

    def close(self) -> None:
        """End the browser process and remove its profile."""
        try:
            self.proc.terminate()
            self.proc.wait(timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            self.proc.kill()
        for fd in (self._cmd_w, self._out_r):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self.profile, ignore_errors=True)


def inspect_page(browser: Browser, path: Path, timeout: float = 60.0) -> dict[str, Any]:
    """Load ``path`` from ``file://`` and report problems and contents.

    Returns
    -------
    dict
        ``console`` (error messages and exceptions), ``failed`` (resources that failed to
        load), ``images``, ``links``, ``ids``, ``title``, ``width`` (of the laid-out page) and
        ``viewport`` [CSS px], ``loaded`` (the load event fired).
    """
    target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = browser.send("Target.attachToTarget", {"targetId": target,
                                                     "flatten": True})["sessionId"]
    for domain in ("Page", "Runtime", "Log", "Network"):
        browser.send(f"{domain}.enable", session=session)
    start = len(browser.events)
    browser.send("Page.navigate", {"url": path.resolve().as_uri()}, session=session)
    loaded = browser.wait_event("Page.loadEventFired", session, timeout)
    probe = browser.send("Runtime.evaluate", {"expression": _PROBE, "returnByValue": True},
                         session=session)
    info = json.loads(probe["result"]["value"])
    console, failed = [], []
    for ev in browser.events[start:]:
        if ev.get("sessionId") != session:
            continue
        m, p = ev.get("method"), ev.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            console.append(" ".join(str(a.get("value", a.get("description", "")))
                                    for a in p.get("args", [])))
        elif m == "Runtime.exceptionThrown":
            console.append(p.get("exceptionDetails", {}).get("text", "exception"))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            console.append(p["entry"].get("text", ""))
        elif m == "Network.loadingFailed":
            failed.append(p.get("errorText", "") + " " + p.get("requestId", ""))
    browser.send("Target.closeTarget", {"targetId": target})
    return {**info, "console": console, "failed": failed, "loaded": loaded}
