#!/usr/bin/env python3
"""A stand-in for fa-server that tests load.sh's own verdict (tests/load/CMakeLists.txt): it prints the line
load.sh waits for, answers every request 200 at first, and after STUB_FAIL_AFTER seconds misbehaves as
STUB_MODE says: "5xx" (500 without Retry-After), "reset" (closes the connection without an answer), or "ok"
(never). SIGTERM: exit 0. The command-line arguments (fa-server's) are ignored."""
import http.server
import os
import signal
import socketserver
import sys
import time

MODE = os.environ.get("STUB_MODE", "ok")
FAIL_AFTER = float(os.environ.get("STUB_FAIL_AFTER", "0"))
START = time.monotonic()


class Handler(http.server.BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"

    def log_message(self, *args):
        pass

    def answer(self):
        length = int(self.headers.get("Content-Length") or 0)
        if length:
            self.rfile.read(length)
        failing = MODE != "ok" and time.monotonic() - START >= FAIL_AFTER
        if failing and MODE == "reset":
            self.close_connection = True
            return
        status = 500 if failing else 200
        body = b'{"status":"ok"}'
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    do_GET = do_POST = do_PUT = do_DELETE = answer


class Server(socketserver.ThreadingMixIn, http.server.HTTPServer):
    daemon_threads = True


def main():
    server = Server(("127.0.0.1", 0), Handler)
    signal.signal(signal.SIGTERM, lambda *_: os._exit(0))
    print(f"listening on http://127.0.0.1:{server.server_address[1]}", flush=True)
    server.serve_forever()


if __name__ == "__main__":
    sys.exit(main())
