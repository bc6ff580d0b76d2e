"""Starts the real fa-server binary on a loopback port for the fault and load tests, and speaks plain HTTP to
it. Python standard library only. Shared by tests/faults/faults_test.py and tests/load/soak_rss.py."""
import http.client
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import tempfile
import threading
import time

SOURCE_DIR = pathlib.Path(os.environ.get("FA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
MAPS = SOURCE_DIR / "examples" / "maps"


def server_binary():
    exe = os.environ.get("FA_SERVER")
    if not exe:
        raise RuntimeError("set FA_SERVER to the fa-server binary (ctest does)")
    return exe


def small_weights():
    """A valid weights document (4 -> 8 tanh -> 3), so the tests need no trained model."""
    def layer(out, inp, act, k):
        return {"weight": [[((r * 7 + c * 3 + k) % 11 - 5) / 10 for c in range(inp)] for r in range(out)],
                "bias": [(r % 5 - 2) / 10 for r in range(out)], "activation": act}
    return {"version": 1, "observation": "robot_frame_pose_sincos", "input_mean": [0, 0, 0, 0],
            "input_scale": [1, 1, 1, 1], "action_turns": [-0.7853981633974483, 0, 0.7853981633974483],
            "step_length": 0.3, "time_step": 0.5,
            "layers": [layer(8, 4, "tanh", 1), layer(3, 8, "identity", 2)], "metadata": {}}


def plan_body(expansions=100, tree="none", map_id=None, **options):
    hist = [{"t": 10.0 + 0.5 * i, "x": 1.0 + 0.3 * i, "y": 0.0, "theta": 0.0} for i in range(4)]
    body = {"robot": {"x": 0.0, "y": 0.0, "theta": 0.0}, "human": {"history": hist},
            "options": dict({"expansions": expansions, "tree": tree}, **options)}
    if map_id:
        body["map"] = {"id": map_id}
        # a free spot of turtlebot3_world, person ahead along +x
        body["robot"] = {"x": -2.0, "y": -0.5, "theta": 0.0}
        body["human"]["history"] = [dict(s, x=s["x"] - 1.5, y=-0.5) for s in hist]
    return json.dumps(body)


class Server:
    """One fa-server process in its own temporary folder (weights + maps). Use as a context manager."""

    def __init__(self, args=(), weights=None, maps=("turtlebot3_world",), start=True):
        self.dir = pathlib.Path(tempfile.mkdtemp(prefix="fa_faults_"))
        self.maps = self.dir / "maps"
        self.maps.mkdir()
        for m in maps:
            shutil.copy(MAPS / f"{m}.yaml", self.maps)
            image = re.search(r"^image:\s*(\S+)", (MAPS / f"{m}.yaml").read_text(), re.M).group(1)
            shutil.copy(MAPS / image, self.maps)
        self.weights = self.dir / "weights.json"
        self.weights.write_text(json.dumps(small_weights()) if weights is None else weights)
        # Writes need a credential: the server gets a token file, request() presents the token.
        self.token = "faults-" + os.urandom(12).hex()
        self.token_file = self.dir / "write-token"
        self.token_file.write_text(self.token + "\n")
        self.token_file.chmod(0o600)
        self.args = list(args)
        self.proc = None
        self.lines = []
        self.port = None
        if start:
            self.start()

    def command(self):
        return [server_binary(), "--host", "127.0.0.1", "--port", "0", "--weights", str(self.weights),
                "--maps", str(self.maps), "--no-access-log", "--write-token-file", str(self.token_file)] + self.args

    def start(self, timeout=30):
        self.proc = subprocess.Popen(self.command(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        ready = threading.Event()

        def drain():
            for line in self.proc.stdout:
                self.lines.append(line.rstrip("\n"))
                m = re.search(r"listening on http://[^:]+:(\d+)", line)
                if m:
                    self.port = int(m.group(1))
                    ready.set()
            ready.set()

        self.drainer = threading.Thread(target=drain, daemon=True)
        self.drainer.start()
        if not ready.wait(timeout) or self.port is None:
            self.stop()
            raise RuntimeError("fa-server did not start:\n" + self.output())
        deadline = time.time() + timeout
        while time.time() < deadline:
            try:
                if self.request("GET", "/readyz")[0] == 200:
                    return
            except OSError:
                pass
            time.sleep(0.01)
        raise RuntimeError("fa-server never became ready:\n" + self.output())

    def output(self):
        return "\n".join(self.lines[-50:])

    def request(self, method, path, body=None, headers=None, timeout=30):
        """(status, headers dict lower-case, body bytes) over a fresh connection, with the write token."""
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            h = {"Content-Type": "application/json"} if body is not None else {}
            h["Authorization"] = "Bearer " + self.token
            h.update(headers or {})
            conn.request(method, path, body=body, headers=h)
            r = conn.getresponse()
            return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
        finally:
            conn.close()

    def auth_header(self):
        """The write token as a raw header line, for tests that write HTTP by hand."""
        return b"Authorization: Bearer " + self.token.encode() + b"\r\n"

    def plan(self, body=None, timeout=30):
        return self.request("POST", "/v1/plan", body if body is not None else plan_body(), timeout=timeout)

    def alive(self):
        return self.proc.poll() is None and self.request("GET", "/livez")[0] == 200

    def signal(self, sig=signal.SIGTERM):
        self.proc.send_signal(sig)

    def wait(self, timeout):
        return self.proc.wait(timeout)

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if self.proc:
            self.drainer.join(5)
            self.proc.stdout.close()

    def rss_kb(self):
        with open(f"/proc/{self.proc.pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()
        if self.proc and self.proc.returncode not in (0, None, -signal.SIGTERM, -signal.SIGKILL):
            print(f"fa-server exited with {self.proc.returncode}:\n{self.output()}")
        shutil.rmtree(self.dir, ignore_errors=True)
