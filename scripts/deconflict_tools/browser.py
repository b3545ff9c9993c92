"""Headless Chromium driven over the DevTools protocol, Python standard
library only, for the tests and benchmarks of the pages deconflict writes.

Why a pipe: `--remote-debugging-pipe` speaks the protocol over two file
descriptors (3: commands in, 4: replies and events out, each message a JSON
text ended by a NUL byte), so no port, no WebSocket client and nothing to
clean up but the process.

    with Browser(width=1200, height=800) as b:
        b.open("file:///tmp/page.html")
        b.evaluate("1 + 1")            # 2
        png = b.screenshot()           # PNG bytes
        b.errors                       # script errors and console errors seen so far

decode_png() and compare_images() compare a screenshot with a reference.
"""
import fcntl
import json
import os
import queue
import shutil
import struct
import subprocess
import tempfile
import threading
import time
import zlib

CHROMIUM = "/usr/bin/chromium"

# WebGL in headless Chromium runs on SwiftShader (software); these flags ask
# for it explicitly rather than relying on the fallback.
FLAGS = ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--no-first-run", "--no-default-browser-check", "--disable-extensions", "--mute-audio",
         "--hide-scrollbars", "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
         "--disable-backgrounding-occluded-windows", "--allow-file-access-from-files"]


class BrowserError(Exception):
    """The browser failed, timed out or answered with an error."""


SKIPPED = 77  # the exit status ctest reads as "skipped" (SKIP_RETURN_CODE)


def available():
    return os.access(CHROMIUM, os.X_OK)


def skip_without_chromium():
    """SKIPPED, with the reason printed, when Chromium is absent; else None."""
    if available():
        return None
    print(f"SKIPPED: {CHROMIUM} not found (scripts/setup.sh installs the Debian package chromium)")
    return SKIPPED


class Checks:
    """The checks of a browser test: one ok/FAIL line each, then the exit
    status (0 when all held, 1 otherwise)."""

    def __init__(self):
        self.failures = []

    def __call__(self, ok, what):
        print(("ok    " if ok else "FAIL  ") + what, flush=True)
        if not ok:
            self.failures.append(what)

    def status(self):
        if self.failures:
            print(f"{len(self.failures)} check(s) failed")
            return 1
        return 0


class Browser:
    def __init__(self, width=1280, height=800, timeout=60.0):
        self.width, self.height, self.timeout = width, height, timeout
        self.errors = []
        self._events = []
        self._next_id = 0
        self._replies = queue.Queue()
        self._profile = tempfile.mkdtemp(prefix="deconflict-chromium-")
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()
        # Copies at 10 and above, so that moving them to 3 and 4 in the child
        # never overwrites one with the other.
        ends = [fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10) for fd in (to_browser_r, from_browser_w)]

        def child_fds():
            os.dup2(ends[0], 3)
            os.dup2(ends[1], 4)

        self._process = subprocess.Popen(
            [CHROMIUM] + FLAGS + [f"--user-data-dir={self._profile}", f"--window-size={width},{height}",
                                  "--remote-debugging-pipe", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            preexec_fn=child_fds, close_fds=False)
        for fd in ends + [to_browser_r, from_browser_w]:
            os.close(fd)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self.session = None

    # ---------------------------------------------------------- protocol --

    def _read(self):
        buffer = b""
        while True:
            try:
                chunk = os.read(self._from_browser, 1 << 16)
            except OSError:
                chunk = b""
            if not chunk:
                self._replies.put(None)
                return
            buffer += chunk
            while b"\0" in buffer:
                message, buffer = buffer.split(b"\0", 1)
                self._replies.put(json.loads(message))

    def send(self, method, params=None, session=True, timeout=None):
        """The result of one command (on the page's session unless
        session=False); BrowserError on an error reply or a timeout."""
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if session and self.session:
            message["sessionId"] = self.session
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            reply = self._wait(deadline, method)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise BrowserError(f"{method}: {reply['error'].get('message')}")
                return reply.get("result", {})
            self._event(reply)

    def _wait(self, deadline, what):
        left = deadline - time.monotonic()
        if left <= 0:
            raise BrowserError(f"{what}: no answer from Chromium in time")
        try:
            reply = self._replies.get(timeout=left)
        except queue.Empty:
            raise BrowserError(f"{what}: no answer from Chromium in time")
        if reply is None:
            raise BrowserError(f"{what}: Chromium closed the connection")
        return reply

    def _event(self, event):
        method = event.get("method", "")
        params = event.get("params", {})
        if method == "Runtime.exceptionThrown":
            d = params.get("exceptionDetails", {})
            self.errors.append(d.get("exception", {}).get("description") or d.get("text", "exception"))
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            self.errors.append(" ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", [])))
        elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
            self.errors.append(params["entry"].get("text", "log error"))
        self._events.append(event)

    def wait_event(self, method, timeout=None):
        """Waits for the next event `method` (or one already seen)."""
        for k, e in enumerate(self._events):
            if e.get("method") == method:
                return self._events.pop(k)
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            event = self._wait(deadline, method)
            self._event(event)
            if event.get("method") == method:
                self._events.remove(event)
                return event

    # ---------------------------------------------------------- page --

    def open(self, url):
        """Loads url in the page at width x height and waits for its load
        event; returns the seconds from navigation to the event."""
        if not self.session:
            targets = self.send("Target.getTargets", session=False)["targetInfos"]
            page = next(t for t in targets if t["type"] == "page")
            self.session = self.send("Target.attachToTarget", {"targetId": page["targetId"], "flatten": True},
                                     session=False)["sessionId"]
            for domain in ("Page", "Runtime", "Log"):
                self.send(f"{domain}.enable")
            self.send("Emulation.setDeviceMetricsOverride",
                      {"width": self.width, "height": self.height, "deviceScaleFactor": 1, "mobile": False})
        began = time.monotonic()
        self.send("Page.navigate", {"url": url})
        self.wait_event("Page.loadEventFired")
        return time.monotonic() - began

    def warm_up(self):
        """Opens a page that creates a WebGL context: the first context of a
        browser starts its GPU process (SwiftShader), which takes seconds on a
        busy machine and is no part of any page's own time."""
        self.open("data:text/html,<canvas id=c></canvas><script>"
                  "document.getElementById('c').getContext('webgl')</script>")

    def evaluate(self, expression, timeout=None):
        """The value of a JavaScript expression (awaited if a promise)."""
        result = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                                "awaitPromise": True}, timeout=timeout)
        if "exceptionDetails" in result:
            d = result["exceptionDetails"]
            raise BrowserError(f"{expression[:60]}: {d.get('exception', {}).get('description') or d.get('text')}")
        return result["result"].get("value")

    def wait_for(self, expression, timeout=10.0):
        """Polls until the expression is truthy; its value."""
        deadline = time.monotonic() + timeout
        while True:
            value = self.evaluate(expression)
            if value:
                return value
            if time.monotonic() > deadline:
                raise BrowserError(f"waited {timeout} s for {expression}")
            time.sleep(0.02)

    def screenshot(self, clip=None):
        """PNG bytes of the page, or of clip = (x, y, width, height)."""
        params = {"format": "png"}
        if clip:
            params["clip"] = dict(zip(("x", "y", "width", "height"), clip), scale=1)
        import base64
        return base64.b64decode(self.send("Page.captureScreenshot", params)["data"])

    def close(self):
        try:
            if self._process.poll() is None:
                try:
                    self.send("Browser.close", session=False, timeout=5)
                except BrowserError:
                    pass
                try:
                    self._process.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    self._process.kill()
                    self._process.wait()
        finally:
            for fd in (self._to_browser, self._from_browser):
                try:
                    os.close(fd)
                except OSError:
                    pass
            shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# -------------------------------------------------------------- images --

def decode_png(data):
    """(width, height, rows): rows of RGB bytes, from an 8-bit RGB or RGBA
    PNG without interlacing (what Chromium writes)."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        raise ValueError(f"unsupported PNG (depth {depth}, colour type {colour}, interlace {interlace})")
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = previous[x]
            c = previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        previous = line
        rows.append(line if channels == 3 else bytearray(v for k, v in enumerate(line) if k % 4 != 3))
    return width, height, rows


def compare_images(a, b):
    """(mean absolute difference per channel, fraction of pixels that differ
    by more than 48 on some channel) of two decoded images of one size."""
    (wa, ha, ra), (wb, hb, rb) = a, b
    if (wa, ha) != (wb, hb):
        return 255.0, 1.0
    total, differing = 0, 0
    for la, lb in zip(ra, rb):
        for x in range(0, len(la), 3):
            d = max(abs(la[x] - lb[x]), abs(la[x + 1] - lb[x + 1]), abs(la[x + 2] - lb[x + 2]))
            total += abs(la[x] - lb[x]) + abs(la[x + 1] - lb[x + 1]) + abs(la[x + 2] - lb[x + 2])
            differing += d > 48
    pixels = wa * ha
    return total / (3 * pixels), differing / pixels
