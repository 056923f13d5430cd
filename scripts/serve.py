#!/usr/bin/env python3
"""Serve the halfcar web page on 127.0.0.1 until Ctrl-C.

    python3 scripts/serve.py [PORT] [--root DIR] [--quiet]

The root is www/ (the unbundled sources, as the e2e tests serve them) unless
--root says otherwise; `make serve` serves dist/site/, the bundled site that
scripts/build.py assembles (a handful of requests per load).

The port comes from the argument, else from the PORT environment variable,
else 8080. If it is taken, the next ports are tried (up to 20). Port 0 lets
the OS pick a free one. Once listening it prints one line,

    halfcar: open http://127.0.0.1:PORT/

which tests can wait for and parse. Responses carry the WebAssembly and
JavaScript MIME types browsers insist on, and no-caching headers, so a
rebuilt www/pkg is always picked up. Standard library only.
"""

from __future__ import annotations

import argparse
import errno
import functools
import os
import signal
import sys
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HOST = "127.0.0.1"
TRIES = 20


class Handler(SimpleHTTPRequestHandler):
    extensions_map = {
        **SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".mjs": "text/javascript",
        ".json": "application/json",
        ".map": "application/json",
        ".css": "text/css",
        ".html": "text/html; charset=utf-8",
        ".svg": "image/svg+xml",
        ".ts": "text/plain; charset=utf-8",
        ".toml": "text/plain; charset=utf-8",
        ".md": "text/plain; charset=utf-8",
    }
    quiet = False

    def end_headers(self) -> None:
        self.send_header("Cache-Control", "no-store, no-cache, must-revalidate, max-age=0")
        self.send_header("Pragma", "no-cache")
        self.send_header("Expires", "0")
        super().end_headers()

    def list_directory(self, path):  # noqa: ARG002 (the stdlib's signature)
        """No directory listings: a folder without index.html is a 404."""
        self.send_error(404, "Not found")
        return None

    def log_message(self, format: str, *args) -> None:  # noqa: A002 (stdlib name)
        if not self.quiet:
            super().log_message(format, *args)


def parse_port(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a port number: {text!r}") from None
    if not 0 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"port out of range: {port}")
    return port


def bind(root: Path, first_port: int, quiet: bool) -> ThreadingHTTPServer:
    handler = functools.partial(type("H", (Handler,), {"quiet": quiet}), directory=str(root))
    ports = [0] if first_port == 0 else range(first_port, min(first_port + TRIES, 65536))
    last_error: OSError | None = None
    for port in ports:
        try:
            return ThreadingHTTPServer((HOST, port), handler)
        except OSError as e:
            if e.errno not in (errno.EADDRINUSE, errno.EACCES):
                raise
            print(f"halfcar: port {port} is busy, trying the next one", file=sys.stderr)
            last_error = e
    raise SystemExit(f"halfcar: no free port in {ports[0]}-{ports[-1]} ({last_error})")


def main() -> None:
    ap = argparse.ArgumentParser(description="Serve halfcar's www/ on 127.0.0.1.")
    ap.add_argument("port", nargs="?", type=parse_port,
                    help="port (default: $PORT or 8080; 0 = any free port)")
    ap.add_argument("--root", type=Path, default=ROOT / "www",
                    help="directory to serve (default: %(default)s)")
    ap.add_argument("--quiet", action="store_true", help="do not log requests")
    args = ap.parse_args()

    port = args.port
    if port is None:
        try:
            port = parse_port(os.environ.get("PORT") or "8080")
        except argparse.ArgumentTypeError as e:
            ap.error(f"PORT: {e}")

    root = args.root.resolve()
    if not (root / "index.html").is_file():
        raise SystemExit(f"halfcar: {root}/index.html not found")
    if not (root / "pkg").is_dir():
        print(f"halfcar: warning: {root}/pkg is missing; run `make build` first", file=sys.stderr)

    # Stop cleanly on Ctrl-C and on SIGTERM, also when started in the
    # background (where a shell may have set SIGINT to be ignored).
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.default_int_handler)

    server = bind(root, port, args.quiet)
    with server:
        print(f"halfcar: open http://{HOST}:{server.server_address[1]}/", flush=True)
        try:
            server.serve_forever()
        except KeyboardInterrupt:
            print("\nhalfcar: stopped", flush=True)


if __name__ == "__main__":
    main()
