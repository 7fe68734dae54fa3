"""`fxtool preview --serve`: the page on 127.0.0.1 only, rebuilt on every load; /changes answers a token of the
effect's and its includes' modification times, which the page polls to reload itself (keeping its widget values)."""
from __future__ import annotations

import html
import os
import sys

from ..diagnostics import FxError, SourceCache, render as render_diagnostic

HOST = "127.0.0.1"


def _token(files) -> str:
    parts = []
    for f in files:
        try:
            st = os.stat(f)
            parts.append(f"{f}:{st.st_mtime_ns}:{st.st_size}")
        except OSError:
            parts.append(f"{f}:missing")
    return "|".join(parts)


def _error_page(e: FxError) -> str:
    """The diagnostic of an effect that no longer loads, and the same change poll (it reloads when fixed)."""
    cache = SourceCache()
    text = "\n".join(render_diagnostic(d, cache, False) for d in e.diagnostics)
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>fxtool preview: error</title></head>"
            "<body style='background:#202024;color:#fbb;font:13px monospace'><pre id='fx-error'>"
            + html.escape(text) + "</pre><script>let seen=null;(function poll(){fetch('/changes',{cache:'no-store'})"
            ".then(r=>r.text()).then(t=>{if(seen!==null&&t!==seen){location.reload();return;}seen=t;"
            "setTimeout(poll,500);}).catch(()=>setTimeout(poll,2000));})();</script></body></html>")


def serve(build, port: int) -> int:
    """Serve `build()` -> (page, files) at http://127.0.0.1:PORT/ until interrupted. The first build's errors
    are the command's (exit 2); later ones are shown on the page."""
    from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

    from ..codes import E_OPTION
    from ..diagnostics import Span, error
    page, files = build()
    watched = {"files": files}

    class Handler(BaseHTTPRequestHandler):
        def do_GET(self):  # noqa: N802 (http.server's name)
            path = self.path.split("?")[0]
            if path == "/changes":
                self._send(_token(watched["files"]), "text/plain")
            elif path in ("/", "/index.html"):
                try:
                    body, watched["files"] = build()
                except FxError as e:
                    watched["files"] = sorted(set(watched["files"]) | {f for d in e.diagnostics
                                                                       for f in [d.span.file] if os.path.isfile(f)})
                    body = _error_page(e)
                self._send(body, "text/html; charset=utf-8")
            else:
                self.send_error(404)

        def _send(self, body: str, kind: str):
            data = body.encode("utf-8")
            self.send_response(200)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(data)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(data)

        def log_message(self, *args):  # quiet: the URL line is the command's output
            pass

    try:
        server = ThreadingHTTPServer((HOST, port), Handler)
    except OSError as e:
        raise error(E_OPTION, f"--serve cannot listen on {HOST}:{port}: {e.strerror or e}",
                    Span("<command line>", 1, 1)) from None
    del page
    sys.stdout.write(f"serving http://{HOST}:{server.server_address[1]}/ (Ctrl-C to stop)\n")
    sys.stdout.flush()
    try:
        server.serve_forever()
    finally:
        server.server_close()
    return 0
