"""A simulated cell with its HMI for the HMI's tests: `ovicut sim --hmi` on a
free port of 127.0.0.1, with a configuration that makes a carcass take a few
seconds (short scan hold and steriliser dwell), and small HTTP helpers."""
import http.client
import json
import os
import re
import signal
import socket
import subprocess
import tempfile
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def fast_config(source_dir, path):
    text = open(os.path.join(source_dir, "config", "cell.sim.toml")).read()
    # A carcass in seconds of real time instead of minutes: robots 4 to 8 times
    # faster than their models (speeds and accelerations), a short scan hold
    # and steriliser dwell.
    for old, new in (("hold_s = 2.0", "hold_s = 0.1"), ("steriliser_dwell_s = 8.0", "steriliser_dwell_s = 0.5"),
                     ("robot_speed_deg_s = 90.0", "robot_speed_deg_s = 720.0"),
                     # a wall-clock Modbus timeout: a loaded CI machine (chromium starting) must not lose the terminal
                     ("response_timeout_ms = 50", "response_timeout_ms = 1000"),
                     ("\nspeed_mm_s = 250\n", "\nspeed_mm_s = 2000\n"), ("\nspeed_mm_s = 500\n", "\nspeed_mm_s = 2000\n"),
                     ("joint_speed_deg_s = [180, 180, 185, 385, 400, 460]",
                      "joint_speed_deg_s = [720, 720, 720, 900, 900, 900]"),
                     ("joint_speed_deg_s = [110, 110, 110, 190, 150, 210]",
                      "joint_speed_deg_s = [440, 440, 440, 760, 600, 840]"),
                     # the robot simulator honours accelerations too: faster robots need both
                     ("joint_accel_deg_s2 = [450, 450, 460, 960, 1000, 1150]",
                      "joint_accel_deg_s2 = [7200, 7200, 7200, 9000, 9000, 9000]"),
                     ("joint_accel_deg_s2 = [180, 180, 180, 310, 250, 350]",
                      "joint_accel_deg_s2 = [2880, 2880, 2880, 4960, 4000, 5600]"),
                     ("accel_mm_s2 = 4000", "accel_mm_s2 = 32000"), ("accel_mm_s2 = 1500", "accel_mm_s2 = 48000")):
        assert old in text, old
        text = text.replace(old, new)
    with open(path, "w") as f:
        f.write(text)


class Cell:
    def __init__(self, binary, source_dir, carcasses=1, fault=None):
        self.dir = tempfile.mkdtemp(prefix="ovicut-hmi-")
        self.port = free_port()
        cfg = os.path.join(self.dir, "cell.toml")
        fast_config(source_dir, cfg)
        args = [binary, "sim", "--config", cfg, "--hmi", f"127.0.0.1:{self.port}", "--out", self.dir,
                "--carcasses", str(carcasses)]
        if fault:
            args += ["--fault", fault]
        self.log = open(os.path.join(self.dir, "sim.log"), "w")
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.time() + 20
        while time.time() < deadline:
            assert self.proc.poll() is None, "ovicut sim ended: " + open(os.path.join(self.dir, "sim.log")).read()
            try:
                if self.get("/api/status")[0] == 200:
                    break
            except OSError:
                pass
            time.sleep(0.1)
        else:
            raise AssertionError("the HMI did not come up")
        self.token = open(os.path.join(self.dir, "hmi.token")).read().strip()

    def url(self, path="/"):
        return f"http://127.0.0.1:{self.port}{path}"

    def request(self, method, path, body=None, headers=None, timeout=5):
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        c.request(method, path, body=body, headers=headers or {})
        r = c.getresponse()
        data = r.read()
        c.close()
        return r.status, data, r

    def get(self, path):
        s, d, _ = self.request("GET", path)
        return s, d

    def status(self):
        s, d = self.get("/api/status")
        assert s == 200, s
        return json.loads(d)

    def command(self, name, token=None, alarm=None):
        body = {"command": name}
        if alarm:
            body["alarm"] = alarm
        h = {"Content-Type": "application/json"}
        if token:
            h["Authorization"] = "Bearer " + token
        s, d, r = self.request("POST", "/api/command", json.dumps(body), h)
        return s, json.loads(d) if d else {}, r

    def wait_state(self, states, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline:
            st = self.status()
            if st["state"] in states:
                return st
            time.sleep(0.05)
        raise AssertionError(f"state {self.status()['state']} not in {states} after {timeout} s")

    def journal(self):
        return open(os.path.join(self.dir, "ovicut.journal")).read()

    def journal_with(self, texts, timeout=5):
        # The journal is written by the controller's own writer, a moment
        # after the command's answer: wait for the records, bounded.
        deadline = time.time() + timeout
        while True:
            j = self.journal()
            if all(t in j for t in texts) or time.time() > deadline:
                return j
            time.sleep(0.05)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
        return self.proc.returncode
