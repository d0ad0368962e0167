#!/usr/bin/env python3
"""Static server for the gggv page: the repository root, with the COOP/COEP headers that make
the page cross-origin isolated (needed for SharedArrayBuffer, so for threads).

    python3 www/serve.py [--port 8000] [--no-isolation]

--no-isolation leaves the headers out, to try the single-threaded fallback.
"""
import argparse
import functools
import http.server
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class Handler(http.server.SimpleHTTPRequestHandler):
    isolation = True
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript", ".mjs": "text/javascript"}

    def end_headers(self):
        if self.isolation:
            self.send_header("Cross-Origin-Opener-Policy", "same-origin")
            self.send_header("Cross-Origin-Embedder-Policy", "require-corp")
        self.send_header("Cross-Origin-Resource-Policy", "same-origin")
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, fmt, *args):
        if len(args) > 1 and str(args[1]).startswith(("4", "5")):
            sys.stderr.write("gggv serve: %s\n" % (fmt % args))


class Server(http.server.ThreadingHTTPServer):
    daemon_threads = True

    def handle_error(self, request, client_address):
        # A browser that closes a connection early is not an error worth printing.
        if isinstance(sys.exc_info()[1], (BrokenPipeError, ConnectionResetError)):
            return
        super().handle_error(request, client_address)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--port", type=int, default=8000)
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--no-isolation", action="store_true")
    a = p.parse_args()
    Handler.isolation = not a.no_isolation
    handler = functools.partial(Handler, directory=ROOT)
    server = Server((a.host, a.port), handler)
    mode = "without COOP/COEP (single-threaded fallback)" if a.no_isolation else "with COOP/COEP (threads)"
    print(f"gggv: serving {ROOT} {mode} at http://{a.host}:{server.server_port}/index.html", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        sys.exit(0)


if __name__ == "__main__":
    main()
