"""A Foxglove-protocol app in the browser for the live view, served from this machine.

    python -m epuck_viz.viewer --install        # once: the app from npm (needs npm)
    python -m epuck_viz.viewer                  # serves it; open the address it prints
    python -m epuck_viz.viewer --connect ws://127.0.0.1:8765 --namespace /epuck1 --port 8080

The app is Foxglove Studio's web build as npm ships it (`@foxglove/studio-base` 1.48.0,
MPL-2.0, a prebuilt bundle for React 17), hosted by this package's page (viewer_site/):
settings and layouts in memory, the live view's layout (foxglove_layout.studio_layout)
selected, the Foxglove WebSocket source connected to `--connect`.

One change to the bundle, made in a copy: it offers the WebSocket subprotocol
`foxglove.websocket.v1`, and foxglove-sdk's server (the live view) accepts only its
successor `foxglove.sdk.v1` (it answers others with HTTP 400); the copy offers the latter.
Everything is served on 127.0.0.1 unless --host says otherwise.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import shutil
import subprocess
import sys
import threading
import time
import urllib.parse
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

from epuck_viz.foxglove_layout import studio_layout
from epuck_viz.live_view import DEFAULT_HOST, DEFAULT_PORT as LIVE_VIEW_PORT, check_port
from safeio import atomic
from safeio.errors import InputError

APP = {"@foxglove/studio-base": "1.48.0", "react": "17.0.2", "react-dom": "17.0.2"}
DEFAULT_PORT = 8080
DIR_ENV = "EPUCK_VIEWER_DIR"
PAGE = Path(__file__).with_name("viewer_site")          # index.html, host.js
LAYOUT_ID = "epuck-ann"                                 # host.js's
OFFERED, ACCEPTED = b'"foxglove.websocket.v1"', b'"foxglove.sdk.v1"'


def default_dir() -> Path:
    return Path(os.environ.get(DIR_ENV) or Path.home() / ".cache" / "epuck-ann" / "viewer")


def bundle(folder: Path) -> Path:
    return folder / "node_modules" / "@foxglove" / "studio-base" / "assets" / "index.js"


def installed(folder: Path) -> bool:
    """The pinned versions are in `folder`."""
    for name, version in APP.items():
        manifest = folder / "node_modules" / name / "package.json"
        try:
            if json.loads(manifest.read_text()).get("version") != version:
                return False
        except (OSError, ValueError):
            return False
    return bundle(folder).is_file()


def install(folder: Path) -> None:
    """npm install of the app and React into `folder` (npm's own registry and cache), unless
    they are there."""
    if installed(folder):
        return
    npm = shutil.which("npm")
    if npm is None:
        raise InputError("npm is not installed (Debian: apt-get install npm); the viewer comes from npm",
                         file="--install")
    folder.mkdir(parents=True, exist_ok=True)
    cmd = [npm, "install", "--prefix", str(folder), "--no-audit", "--no-fund", "--loglevel=error",
           *(f"{name}@{version}" for name, version in APP.items())]
    if subprocess.run(cmd).returncode != 0:
        raise InputError("npm install failed (see above)", file=str(folder))


def patched_bundle(folder: Path) -> Path:
    """The bundle, offering foxglove-sdk's subprotocol: made once, beside the original."""
    out = folder / "patched" / f"studio-base-{APP['@foxglove/studio-base']}.js"
    if out.is_file():
        return out
    text = bundle(folder).read_bytes()
    if OFFERED not in text:
        raise InputError(f"the app offers no {OFFERED.decode()} subprotocol: not version "
                         f"{APP['@foxglove/studio-base']}", file=str(bundle(folder)))
    return atomic.write_bytes(out, text.replace(OFFERED, ACCEPTED))


class Handler(SimpleHTTPRequestHandler):
    """The host page, React, the app's chunks and the patched bundle, each from its folder;
    `/layout.json` from memory."""

    def do_GET(self):
        if urllib.parse.urlsplit(self.path).path == "/layout.json":
            body = self.server.layout
            self.send_response(200)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)
            return
        super().do_GET()

    def translate_path(self, path: str) -> str:
        clean = urllib.parse.urlsplit(path).path
        if clean == "/studio/assets/index.js":
            return str(self.server.bundle)
        for prefix, folder in self.server.routes:
            if clean.startswith(prefix):
                self.directory = str(folder)
                return super().translate_path("/" + clean[len(prefix):])
        self.directory = str(PAGE)
        return super().translate_path(clean)

    def log_message(self, format, *args):           # quiet: a page load is some 60 requests
        pass


class ViewerServer(ThreadingHTTPServer):
    daemon_threads = True

    def __init__(self, folder: Path, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT,
                 namespace: str = "", extent: float = 1.0) -> None:
        if not installed(folder):
            raise InputError(f"the viewer app is not installed in {folder}: run "
                             "python -m epuck_viz.viewer --install (needs npm)", file=str(folder))
        self.bundle = patched_bundle(folder)
        modules = folder / "node_modules"
        self.routes = [("/react/", modules / "react"), ("/react-dom/", modules / "react-dom"),
                       ("/studio/assets/", modules / "@foxglove" / "studio-base" / "assets")]
        self.layout = json.dumps(studio_layout(namespace, extent)).encode()
        try:
            super().__init__((host, port), Handler)
        except OSError as err:
            raise InputError(f"cannot serve the viewer there: {err.strerror}", file=f"http://{host}:{port}") from None

    def url(self, connect: str) -> str:
        host, port = self.server_address[:2]
        query = urllib.parse.urlencode({"ds": "foxglove-websocket", "ds.url": connect, "layoutId": LAYOUT_ID})
        return f"http://{host}:{port}/?{query}"

    @contextlib.contextmanager
    def started(self):
        """Serving from a thread of its own while the block runs."""
        thread = threading.Thread(target=self.serve_forever, name="viewer", daemon=True)
        thread.start()
        try:
            yield self
        finally:
            self.shutdown()
            self.server_close()
            thread.join()


CHROMIUM_ENV = "EPUCK_CHROMIUM"
CHROMIUM_ARGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]  # WebGL without a GPU
TOOLTIP = "Open settings to configure topics and layers."     # the 3-D panel's first-run hint


def chromium() -> str:
    """The browser: $EPUCK_CHROMIUM, or Debian's chromium (apt-get install chromium)."""
    found = os.environ.get(CHROMIUM_ENV) or shutil.which("chromium") or shutil.which("chromium-browser")
    if not found:
        raise InputError("no Chromium here (Debian: apt-get install chromium; or set EPUCK_CHROMIUM)",
                         file="--screenshot")
    return found


@contextlib.contextmanager
def headless_page(url: str, width: int = 1400, height: int = 850):
    """`url` open in a headless Chromium driven by Playwright: the page, for a screenshot on a
    machine without a display (and for the tests)."""
    from playwright.sync_api import sync_playwright    # heavy: a browser driver
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium(), args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": width, "height": height})
            page.goto(url)
            yield page
        finally:
            browser.close()


def dismiss_tooltip(page) -> None:
    hint = page.get_by_text(TOOLTIP)
    if hint.count():
        hint.locator("xpath=..").get_by_role("button").first.click()


def screenshot(url: str, out: Path, wait_s: float) -> Path:
    with headless_page(url) as page:
        time.sleep(wait_s)                              # the panels fill with live data
        dismiss_tooltip(page)
        time.sleep(0.5)
        return atomic.write_bytes(out, page.screenshot())


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m epuck_viz.viewer", description=__doc__.split("\n\n")[0])
    p.add_argument("--install", action="store_true", help="install the app from npm and stop")
    p.add_argument("--connect", default=f"ws://{DEFAULT_HOST}:{LIVE_VIEW_PORT}",
                   help="the live view's address (default %(default)s)")
    p.add_argument("--namespace", default="", help="the robot's namespace, e.g. /epuck1")
    p.add_argument("--extent", type=float, default=1.0, help="the arena's size in m, for the 3-D view")
    p.add_argument("--port", type=int, default=DEFAULT_PORT, help="HTTP port (default %(default)s; 0: any free one)")
    p.add_argument("--host", default=DEFAULT_HOST, help="address to serve on (default %(default)s)")
    p.add_argument("--screenshot", type=Path, metavar="PNG",
                   help="open the app in a headless Chromium, save what it shows after --wait s, and stop")
    p.add_argument("--wait", type=float, default=10.0, help="seconds before the screenshot (default %(default)s)")
    p.add_argument("--dir", type=Path, default=None, help=f"where the app is installed (default ${DIR_ENV} "
                                                          "or ~/.cache/epuck-ann/viewer)")
    return p


def check_args(args) -> None:
    check_port(args.port, "--port")
    if urllib.parse.urlsplit(args.connect).scheme not in ("ws", "wss"):
        raise InputError(f"not a WebSocket address (ws://host:port): {args.connect!r}", file="--connect")
    if not args.extent > 0:
        raise InputError(f"the arena's size is positive, got {args.extent}", file="--extent")
    if args.screenshot is not None:
        atomic.check_target(args.screenshot, "--screenshot", ".png")
        chromium()


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    folder = args.dir or default_dir()
    try:
        check_args(args)
        if args.install:
            install(folder)
            print(f"the viewer app is in {folder}")
            return 0
        server = ViewerServer(folder, args.host, args.port, args.namespace, args.extent)
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if args.screenshot is not None:
        with server.started():
            print(f"wrote {screenshot(server.url(args.connect), args.screenshot, args.wait)}")
        return 0
    print(f"open {server.url(args.connect)}", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
