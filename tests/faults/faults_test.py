#!/usr/bin/env python3
"""Fault tests against the real fa-server binary on loopback (issue 9): slow clients, a cached map's files
deleted or corrupted, broken weights at start, SIGTERM under load, an interrupted PUT, hostile bodies.
Run one: FA_SERVER=build/server/fa-server python3 tests/faults/faults_test.py FaultTests.test_sigterm_under_load
"""
import concurrent.futures
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fa_harness import SOURCE_DIR, Server, plan_body, server_binary, small_weights  # noqa: E402

READ_TIMEOUT_S = 10  # fa-server's read timeout (service.cpp set_read_timeout)


def raw_connect(port):
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    return s


def closed_by_peer(sock, wait):
    """True when the server closes (EOF or reset) within `wait` seconds without answering bytes we need."""
    sock.settimeout(wait)
    try:
        while True:
            data = sock.recv(4096)
            if not data:
                return True
    except (ConnectionResetError, BrokenPipeError):
        return True
    except socket.timeout:
        return False


class FaultTests(unittest.TestCase):
    def assertNo5xx(self, status, body=b""):
        self.assertLess(status, 500, body[:300])

    # --- slow clients -------------------------------------------------------------------------------------
    def trickle_run(self, srv, tricklers, run_for):
        """Opens `tricklers` connections that each send one byte a second of a large POST, plans on fresh
        connections meanwhile for `run_for` seconds; returns (plan latencies, [drop time or None])."""
        stop = threading.Event()
        socks = [raw_connect(srv.port) for _ in range(tricklers)]
        payload = b"POST /v1/plan HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n" \
                  b"Content-Length: 100000\r\n\r\n" + b"[" * 100000
        dropped = [None] * tricklers
        start = time.time()

        def trickle(i, s):
            for k in range(len(payload)):
                if stop.is_set():
                    return
                try:
                    s.sendall(payload[k:k + 1])
                except OSError:
                    dropped[i] = time.time() - start
                    return
                time.sleep(1.0)

        threads = [threading.Thread(target=trickle, args=(i, s), daemon=True) for i, s in enumerate(socks)]
        for t in threads:
            t.start()
        time.sleep(1.5)
        latencies = []
        try:
            while time.time() - start < run_for:
                t0 = time.time()
                status, _, body = srv.plan(timeout=READ_TIMEOUT_S + 30)
                latencies.append(time.time() - t0)
                self.assertEqual(status, 200, body[:300])
                time.sleep(0.2)
        finally:
            stop.set()
            for t in threads:
                t.join(3)
            for s in socks:
                s.close()
        return latencies, dropped

    def test_slow_client_trickle(self):
        """Trickling connections (one byte a second, so each recv() is well inside httplib's per-read timeout)
        are dropped once they fall behind the request budget (about the read timeout), and plans on other
        connections keep being answered promptly the whole time."""
        with Server(["--threads", "1", "--queue", "2"]) as srv:  # 1 + 2 + 16 = 19 connection threads
            latencies, dropped = self.trickle_run(srv, 12, READ_TIMEOUT_S + 8)
            worst = max(latencies)
            self.assertLess(worst, 2.0, f"a plan waited {worst:.1f} s behind trickling connections")
            still_open = [i for i, d in enumerate(dropped) if d is None]
            self.assertEqual(still_open, [], f"tricklers {still_open} were never dropped in {READ_TIMEOUT_S + 8} s "
                             f"(read timeout {READ_TIMEOUT_S} s); drop times {dropped}")
            self.assertTrue(srv.alive())

    def test_trickle_flood_bounded(self):
        """More tricklers than connection threads: every connection thread is held, so plans wait, but only
        until the tricklers are dropped (read timeout), never indefinitely."""
        with Server(["--threads", "1", "--queue", "1", "--http-threads", "4"]) as srv:
            latencies, dropped = self.trickle_run(srv, 8, READ_TIMEOUT_S + 12)
            worst = max(latencies)
            self.assertLess(worst, READ_TIMEOUT_S + 6, f"a plan waited {worst:.1f} s behind a trickle flood")
            self.assertGreaterEqual(len(latencies), 3)
            self.assertTrue(srv.alive())

    def test_stalled_headers_dropped(self):
        """A connection that sends half a request line and stalls is closed after the read timeout."""
        with Server(["--threads", "1"]) as srv:
            s = raw_connect(srv.port)
            s.sendall(b"POST /v1/pl")
            t0 = time.time()
            self.assertTrue(closed_by_peer(s, READ_TIMEOUT_S + 5), "a stalled connection was never closed")
            self.assertLess(time.time() - t0, READ_TIMEOUT_S + 5)
            s.close()
            self.assertEqual(srv.plan()[0], 200)

    # --- map cache faults ---------------------------------------------------------------------------------
    def test_cached_map_deleted(self):
        with Server(["--threads", "1"]) as srv:
            body = plan_body(map_id="turtlebot3_world")
            status, _, b = srv.plan(body)
            self.assertEqual(status, 200, b)
            self.assertEqual(json.loads(b)["stats"]["map_cache"], "miss")
            self.assertEqual(json.loads(srv.plan(body)[2])["stats"]["map_cache"], "hit")
            for f in srv.maps.iterdir():
                f.unlink()
            for _ in range(3):
                status, headers, b = srv.plan(body)
                self.assertIn(status, (200, 404), b)
                if status == 404:
                    self.assertTrue(headers["content-type"].startswith("application/problem+json"))
            status, _, b = srv.request("GET", "/v1/maps/turtlebot3_world")
            self.assertIn(status, (200, 404), b)
            self.assertTrue(srv.alive())

    def test_cached_map_corrupted(self):
        with Server(["--threads", "1"]) as srv:
            body = plan_body(map_id="turtlebot3_world")
            self.assertEqual(srv.plan(body)[0], 200)
            image = srv.maps / "turtlebot3_world.pgm"
            image.write_bytes(b"P5\n384 384\n255\n" + b"\x00" * 100)  # truncated: a different size and mtime
            for _ in range(3):
                status, headers, b = srv.plan(body)
                self.assertIn(status, (200, 422), b)
                if status == 422:
                    self.assertTrue(headers["content-type"].startswith("application/problem+json"))
                    self.assertIn("turtlebot3_world", json.loads(b)["detail"])
            (srv.maps / "turtlebot3_world.yaml").write_text("image: [unterminated\n")
            status, _, b = srv.plan(body)
            self.assertIn(status, (200, 422), b)
            self.assertIn(srv.request("GET", "/v1/maps/turtlebot3_world")[0], (200, 422))
            self.assertIn(srv.request("GET", "/v1/maps")[0], (200,))
            self.assertTrue(srv.alive())

    # --- weights at start ---------------------------------------------------------------------------------
    def start_fails(self, weights_text=None, missing=False):
        srv = Server(start=False, weights=weights_text)
        try:
            if missing:
                srv.weights.unlink()
            t0 = time.time()
            p = subprocess.run(srv.command(), capture_output=True, text=True, timeout=30)
            self.assertNotEqual(p.returncode, 0, "fa-server started with bad weights")
            self.assertLess(time.time() - t0, 10)
            out = p.stdout + p.stderr
            self.assertIn("weights", out.lower())
            self.assertIn(str(srv.weights), out, "the message does not name the weights file")
            self.assertNotIn("listening on", out)
            return out
        finally:
            srv.__exit__()

    def test_missing_weights(self):
        self.start_fails(missing=True)

    def test_corrupt_weights(self):
        good = json.dumps(small_weights())
        self.start_fails(good[: len(good) // 2])          # truncated
        self.start_fails("\x00\xff garbage")               # not JSON
        bad_shape = small_weights()
        bad_shape["layers"][1]["weight"] = [[0.0] * 5] * 3  # 8 outputs feed 5 inputs
        out = self.start_fails(json.dumps(bad_shape))
        self.assertIn("layer", out)

    # --- SIGTERM under load -------------------------------------------------------------------------------
    def test_sigterm_under_load(self):
        with Server(["--threads", "2", "--queue", "16"]) as srv:
            slow = plan_body(expansions=20000, tree="full", method="mcts_drl")  # runs its 20000
            t0 = time.time()
            probe = srv.plan(slow)
            single = time.time() - t0
            self.assertEqual(probe[0], 200)
            n = 8
            with concurrent.futures.ThreadPoolExecutor(n) as pool:
                futures = [pool.submit(srv.plan, slow, 60) for _ in range(n)]
                time.sleep(min(0.3, single / 3) + 0.05)
                srv.signal(signal.SIGTERM)
                t_sig = time.time()
                results = [f.result() for f in futures]
            for status, headers, body in results:
                # Admitted before the signal: a full answer. A 503 is allowed only for requests that arrived
                # after it; a dropped connection never (f.result() would have raised).
                self.assertIn(status, (200, 503), body[:200])
                if status == 200:
                    self.assertIn("goal", json.loads(body))
            self.assertGreaterEqual(sum(1 for r in results if r[0] == 200), 2)
            rc = srv.wait(10)
            self.assertEqual(rc, 0, srv.output())
            self.assertLess(time.time() - t_sig, 5 + 8 * single, "fa-server took too long to stop")

    # --- interrupted upload -------------------------------------------------------------------------------
    def test_interrupted_put_keeps_old_map(self):
        with Server(["--threads", "1"], maps=()) as srv:
            grid = {"resolution": 0.1, "width": 40, "height": 30, "origin": {"x": -2.0, "y": -1.5, "theta": 0.0},
                    "data": [0] * 1200}
            status, _, b = srv.request("PUT", "/v1/maps/room", json.dumps(grid))
            self.assertIn(status, (200, 201), b)
            version = json.loads(srv.request("GET", "/v1/maps/room")[2])["version"]
            files = sorted(p.name for p in srv.maps.iterdir())
            replacement = json.dumps(dict(grid, data=[100] * 1200)).encode()
            for cut in (len(replacement) // 2, 10):
                s = raw_connect(srv.port)
                s.sendall(b"PUT /v1/maps/room HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n" +
                          srv.auth_header() + b"Content-Length: %d\r\n\r\n" % len(replacement) + replacement[:cut])
                s.close()  # the client dies half way
            # and one that stalls half way until the server gives up on it
            s = raw_connect(srv.port)
            s.sendall(b"PUT /v1/maps/room HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n" +
                      srv.auth_header() + b"Content-Length: %d\r\n\r\n" % len(replacement) +
                      replacement[: len(replacement) // 2])
            closed_by_peer(s, READ_TIMEOUT_S + 5)
            s.close()
            status, _, b = srv.request("GET", "/v1/maps/room")
            self.assertEqual(status, 200, b)
            self.assertEqual(json.loads(b)["version"], version, "an interrupted PUT replaced the map")
            self.assertEqual(sorted(p.name for p in srv.maps.iterdir()), files, "stray files were left behind")
            status, _, b = srv.plan(json.dumps({"robot": {"x": 0, "y": 0, "theta": 0},
                                                "human": {"history": [{"t": 0, "x": 1, "y": 0}, {"t": 0.5, "x": 1.2, "y": 0}]},
                                                "map": {"id": "room"}, "options": {"expansions": 50}}))
            self.assertEqual(status, 200, b)
            self.assertEqual(json.loads(b)["status"], "ok", "the old, free map should still be there")

    # --- durable, atomic uploads ----------------------------------------------------------------------------
    @staticmethod
    def pgm(i):
        """A map image of its own size per upload i (so the image tells which upload it came from)."""
        w, h = 20 + i % 13, 15 + i % 11
        return b"P5\n%d %d\n255\n" % (w, h) + bytes(254 if (x + y) % 7 else 0 for y in range(h) for x in range(w)), w

    def put_image(self, srv, i, timeout=30):
        image, _ = self.pgm(i)
        return srv.request("PUT", f"/v1/maps/m?resolution=0.05&origin_x={i}&origin_y=0", image,
                           {"Content-Type": "image/x-portable-graymap"}, timeout=timeout)

    def test_sigkill_during_uploads(self):
        """FA_SIGKILL_UPLOADS (200) map_server uploads (an image and the YAML that names it: two files and the
        version), each SIGKILLed at a random point of its PUT. After every restart the map is wholly the one
        before (its version, its image's size, its YAML's origin) or wholly the new one with the next version,
        and the folder holds nothing else."""
        import random
        rng = random.Random(int(os.environ.get("FA_SIGKILL_SEED", "16")))
        n = int(os.environ.get("FA_SIGKILL_UPLOADS", "200"))
        with Server(["--threads", "1"], maps=()) as srv:
            status, _, b = self.put_image(srv, 0)
            self.assertEqual(status, 201, b)
            t0 = time.time()
            for k in range(1, 6):
                self.assertEqual(self.put_image(srv, 1000 + k)[0], 200)
            put_s = (time.time() - t0) / 5
            state = (json.loads(srv.request("GET", "/v1/maps/m")[2])["version"], 1005)
            outcomes = {"old": 0, "new": 0}
            for i in range(1, n + 1):
                image, _ = self.pgm(i)
                s = raw_connect(srv.port)
                s.sendall(b"PUT /v1/maps/m?resolution=0.05&origin_x=%d&origin_y=0 HTTP/1.1\r\nHost: x\r\n"
                          b"Content-Type: image/x-portable-graymap\r\n" % i + srv.auth_header() +
                          b"Content-Length: %d\r\n\r\n" % len(image) + image)
                time.sleep(rng.uniform(0, 1.5 * put_s))
                srv.proc.kill()
                srv.proc.wait()
                s.close()
                srv.drainer.join(5)
                srv.proc.stdout.close()
                srv.port = None
                srv.start()
                status, _, b = srv.request("GET", "/v1/maps/m")
                self.assertEqual(status, 200, f"upload {i}: the map is gone: {b[:300]}")
                info = json.loads(b)
                seen = (info["version"], info["width"], info["origin"]["x"])
                old = (state[0], self.pgm(state[1])[1], float(state[1]))
                new = (state[0] + 1, self.pgm(i)[1], float(i))
                self.assertIn(seen, (old, new), f"upload {i} killed: a torn map (version, image width, YAML "
                                                f"origin_x) = {seen}; before {old}, after {new}")
                outcomes["new" if seen == new else "old"] += 1
                if seen == new:
                    state = (state[0] + 1, i)
                names = sorted(p.name for p in srv.maps.iterdir())
                self.assertEqual(names, ["m.pgm", "m.version", "m.yaml"], f"upload {i}: leftovers {names}")
            print(f"\n{n} killed uploads: {outcomes['old']} left the old map, {outcomes['new']} the new one "
                  f"(a PUT took {1e3 * put_s:.1f} ms)")

    def test_put_is_durable_before_the_answer(self):
        """The system calls of one PUT (strace): every new file is fsynced before it is renamed into place, a
        commit record is made durable (folder fsynced) before the first visible rename, and the folder is
        fsynced after the last one, before the 201 is sent."""
        import re
        import shutil
        strace = shutil.which("strace")
        if not strace:
            self.skipTest("strace is not installed")
        srv = Server(["--threads", "1"], maps=(), start=False)
        trace = srv.dir / "trace.txt"
        command = srv.command
        srv.command = lambda: [strace, "-f", "-qq", "-y", "-s", "24", "-o", str(trace), "-e",
                               "trace=fsync,fdatasync,rename,renameat,renameat2,sendmsg,writev,sendto"] + command()
        try:
            srv.start()
        except RuntimeError as e:
            srv.__exit__()
            self.skipTest(f"fa-server does not start under strace here: {e}")
        try:
            status, _, b = self.put_image(srv, 1)
            self.assertEqual(status, 201, b)
        finally:
            # The server is strace's child: stop it, not strace (which would detach and leave it running).
            with open(f"/proc/{srv.proc.pid}/task/{srv.proc.pid}/children") as f:
                for pid in f.read().split():
                    os.kill(int(pid), signal.SIGTERM)
            srv.proc.wait(10)
            lines = trace.read_text().splitlines() if trace.exists() else []
            maps_folder = str(srv.maps)
            srv.__exit__()
        maps = re.escape(maps_folder)
        answer = next(k for k, l in enumerate(lines) if "HTTP/1.1 201" in l)
        renames = [(k, m.group(1), m.group(2)) for k, l in enumerate(lines[:answer])
                   if (m := re.search(r'rename(?:at2?)?\(.*?"(' + maps + r'/[^"]+)".*?"(' + maps + r'/[^"]+)"', l))]
        self.assertTrue(renames, "no rename into the maps folder before the answer")
        fsynced = {k: m.group(1) for k, l in enumerate(lines) if (m := re.search(r"f(?:data)?sync\(\d+<([^>]+)>", l))}
        record = [k for k, src, dst in renames if dst.endswith(".commit")]
        self.assertEqual(len(record), 1, f"no commit record renamed into place: {renames}")
        visible = [(k, src, dst) for k, src, dst in renames if not os.path.basename(dst).startswith(".")]
        self.assertTrue({os.path.basename(d) for _, _, d in visible} >= {"m.pgm", "m.yaml", "m.version"}, visible)
        for k, src, dst in renames:
            self.assertTrue(any(path == src and j < k for j, path in fsynced.items()),
                            f"{src} was renamed to {dst} without an fsync first")
        self.assertTrue(any(path == maps_folder and record[0] < j < visible[0][0] for j, path in fsynced.items()),
                        "the commit record was not durable (folder fsynced) before the map's files changed")
        self.assertTrue(any(path == maps_folder and visible[-1][0] < j < answer for j, path in fsynced.items()),
                        "the folder was not fsynced after the last rename and before the answer")

    # --- hostile bodies -----------------------------------------------------------------------------------
    def test_hostile_bodies(self):
        """Bodies that break naive parsers answer 4xx and never crash or 5xx the server."""
        with Server(["--threads", "1", "--max-body-kb", "4096"]) as srv:
            bodies = {
                "deep arrays": b"[" * 2_000_000,
                "deep objects": b'{"a":' * 500_000,
                "number overflow": b'{"robot":{"x":1e999,"y":0,"theta":0},"human":{"history":[]}}',
                "huge exponent in history": json.dumps({"robot": {"x": 0, "y": 0, "theta": 0},
                                                        "human": {"history": [{"t": 0, "x": 0, "y": 0},
                                                                              {"t": 1, "x": 1e308, "y": -1e308}]}}).encode(),
                "tiny dt": json.dumps({"robot": {"x": 0, "y": 0, "theta": 0},
                                       "human": {"history": [{"t": 0, "x": 0, "y": 0},
                                                             {"t": 5e-324, "x": 1, "y": 1}]}}).encode(),
                "nul bytes": b'{"robot":\x00}',
                "invalid utf-8": b'{"robot":{"x":0,"y":0,"theta":0},"human":{"history":[]},"map":{"id":"\xff\xfe"}}',
                "too large": b" " * (4096 * 1024 + 1),
            }
            for name, body in bodies.items():
                with self.subTest(body=name):
                    status, headers, b = srv.request("POST", "/v1/plan", body)
                    self.assertNo5xx(status, b)
                    if status != 200:
                        self.assertTrue(headers.get("content-type", "").startswith("application/problem+json"), name)
                    else:  # an answer, then one the schema allows: no null where a number belongs
                        doc = json.loads(b)
                        for node in doc["tree"]["nodes"]:
                            self.assertIsInstance(node["value"], (int, float), f"{name}: node {node['id']}")
                    self.assertTrue(srv.alive(), f"fa-server died on {name}")


    def test_hostile_map_uploads(self):
        """Uploads crafted to exhaust the stack or memory answer 4xx; the server and its old maps survive."""
        with Server(["--threads", "1", "--max-body-kb", "4096"]) as srv:
            head = b"# Octomap OcTree binary file\nid OcTree\nsize 4000000\nres 0.1\ndata\n"
            uploads = {
                # an inner node under an inner node, 2 million levels deep (OctoMap trees have 16 levels)
                "deep octree": ("?format=bt", "application/octet-stream", head + b"\x03\x00" * 2_000_000),
                "truncated octree": ("?format=bt", "application/octet-stream", head + b"\x03\x00" * 10),
                "octree with res 0": ("?format=bt", "application/octet-stream",
                                      head.replace(b"res 0.1", b"res 0") + b"\x03\x00" * 15 + b"\x02\x40"),
                # a PGM header claiming 32768 x 32768 pixels (1 GiB decoded) on a few bytes
                "huge pgm": ("?resolution=0.05", "image/x-portable-graymap", b"P5\n32768 32768\n255\n" + b"\0" * 64),
                "huge ppm as pgm": ("?resolution=0.05", "image/x-portable-graymap",
                                    b"P6\n30000 30000\n255\n" + b"\0" * 64),
                # a PNG signature + IHDR claiming 60000 x 60000 (3.4 GB decoded) in 33 bytes
                "huge png": ("?resolution=0.05", "image/png",
                             b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\xea\x60\0\0\xea\x60\x08\0\0\0\0" + b"\0" * 4),
                # "P5" without the space OpenCV's netpbm reader wants: reached GDCM, which allocated 4 GB
                "pgm magic without space": ("?resolution=0.05", "image/x-portable-graymap",
                                            (SOURCE_DIR / "tests/fuzz/regressions/fuzz_map_image/pnm-no-space-gdcm-4gb")
                                            .read_bytes()),
                "grid of 20000 x 20000": ("", "application/json",
                                          b'{"resolution":0.05,"width":20000,"height":20000,'
                                          b'"origin":{"x":0,"y":0,"theta":0},"data":[0]}'),
            }
            for name, (query, ctype, body) in uploads.items():
                with self.subTest(upload=name):
                    status, headers, b = srv.request("PUT", "/v1/maps/hostile" + query, body,
                                                     {"Content-Type": ctype}, timeout=60)
                    self.assertIn(status, (400, 413, 415, 422), b[:300])
                    self.assertTrue(srv.alive(), f"fa-server died on {name}:\n{srv.output()}")
            self.assertEqual(srv.plan(plan_body(map_id="turtlebot3_world"))[0], 200)

if __name__ == "__main__":
    server_binary()
    unittest.main(verbosity=2)
