"""The HMI's API over HTTP on 127.0.0.1 against a running simulated cell
(`ovicut sim --hmi`): the page and its assets, status following the cycle,
commands with and without the token, the back-off after wrong tokens, an
unknown command, requests too large or too slow cut off, and every command
journaled with its source. Usage: hmi_api_test.py OVICUT_BINARY SOURCE_DIR"""
import json
import socket
import sys
import time

from hmi_rig import Cell


def check(cond, what):
    if not cond:
        raise AssertionError(what)
    print("ok  ", what)


def page(cell):
    s, d, r = cell.request("GET", "/")
    check(s == 200 and b"<title>ovicut cell</title>" in d, "GET / serves the embedded page")
    check(r.getheader("Access-Control-Allow-Origin") is None, "no CORS header: other sites cannot read answers")
    check("frame-ancestors 'none'" in (r.getheader("Content-Security-Policy") or ""), "page may not be framed")
    for a in ("/hmi.js", "/hmi.css"):
        check(cell.get(a)[0] == 200, f"GET {a} from the binary")
    check(cell.get("/nothing")[0] == 404, "unknown path 404")
    check(cell.request("DELETE", "/api/status")[0] == 405, "DELETE is 405")


def unauthorised(cell):
    s, j, r = cell.command("Reset")
    check(s == 401 and "Bearer" in (r.getheader("WWW-Authenticate") or ""), "Reset without a token: 401")
    check(cell.status()["state"] == "Stopped", "and nothing happened")
    # Three wrong tokens, then the right one is refused until the back-off ends.
    for k in range(3):
        s, j, _ = cell.command("Reset", token="wrong-token-%d-xxxxxxxx" % k)
        check(s == 401, f"wrong token {k + 1}: 401")
    s, j, r = cell.command("Reset", token=cell.token)
    check(s == 429 and int(r.getheader("Retry-After")) >= 1, "after 3 wrong tokens even the right one waits: 429")
    time.sleep(int(r.getheader("Retry-After")) + 0.2)
    s, j, _ = cell.command("Frobnicate", token=cell.token)
    check(s == 400 and "unknown command" in j["error"], "unknown command with the token: 400")
    s, j, _ = cell.request("POST", "/api/command", "not json", {"Authorization": "Bearer " + cell.token})[:2] + (None,)
    check(s == 400, "a body that is not JSON: 400")


def limits(cell):
    auth = {"Authorization": "Bearer " + cell.token, "Content-Type": "application/json"}
    s, d, _ = cell.request("POST", "/api/command", "x" * 100000, auth)
    check(s == 413, "a 100 kB command body: 413")
    s, d, _ = cell.request("GET", "/api/status", None, {"X-Padding": "y" * 20000})
    check(s in (413, 431, 400), f"20 kB of headers refused ({s})")
    # Too slow: half a request line, then silence; the server hangs up.
    t0 = time.time()
    with socket.create_connection(("127.0.0.1", cell.port), timeout=10) as so:
        so.sendall(b"GET /api/status HTTP/1.1\r\nHost: x\r\n")
        try:
            data = so.recv(4096)
        except ConnectionResetError:
            data = b""
    dt = time.time() - t0
    check(dt < 5 and b"200 OK" not in data, f"headers never finished: cut off after {dt:.1f} s")
    # A body that never arrives in full.
    t0 = time.time()
    with socket.create_connection(("127.0.0.1", cell.port), timeout=10) as so:
        so.sendall(b"POST /api/command HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + cell.token.encode() +
                   b"\r\nContent-Length: 60\r\n\r\n{\"comm")
        data = so.recv(4096)
    dt = time.time() - t0
    check(dt < 5 and b" 408 " in data.split(b"\r\n")[0], f"a body that stops arriving: 408 after {dt:.1f} s")
    check(cell.status()["state"] == "Stopped", "and none of it reached the cell")


def cycle(cell):
    s, j, _ = cell.command("Start", token=cell.token)
    check(s == 409 and j["verdict"] == "refused", "Start while Stopped: 409, the cell's verdict")
    s, j, _ = cell.command("Reset", token=cell.token)
    check(s == 200 and j["verdict"] == "ok", "Reset with the token: 200")
    cell.wait_state(["Idle"], 20)
    seq0 = cell.status()["sequence"]
    s, j, _ = cell.command("Start", token=cell.token)
    check(s == 200, "Start with the token: 200")
    phases, t_end = set(), time.time() + 40
    while time.time() < t_end:
        st = cell.status()
        if st["phase"]:
            phases.add(st["phase"])
        if st["counters"]["carcasses_completed"] + st["counters"]["carcasses_aborted"] >= 1:
            break
        time.sleep(0.05)
    st = cell.status()
    check(st["counters"]["carcasses_completed"] == 1, f"one carcass completed (phases seen: {sorted(phases)})")
    check(len(phases) >= 4, "status followed the cycle through its phases")
    check(st["sequence"] > seq0, "the snapshot's sequence moves")
    s, d = cell.get("/api/plan/latest.svg")
    check(s == 200 and b"<svg" in d, "the last plan's picture")
    c = json.loads(cell.get("/api/calibration")[1])
    check(c["valid"] is True and c["age_days"] < 1 and "residual_rms" in c, "calibration valid, its age and residuals")
    s, j, _ = cell.command("Acknowledge", token=cell.token, alarm="PRESSURE_LOW")
    check(s == 409, "acknowledging an alarm that is not active: 409")
    journal = cell.journal()
    check("type=command" in journal and "Reset from hmi 127.0.0.1:" in journal, "commands journaled with source hmi")
    check("Start from hmi 127.0.0.1:" in journal and "refused" in journal, "refused ones too")


def calibration_commands(cell):
    # After the carcass: nothing runs, so the cell takes calibration requests.
    cell.wait_state(["Complete", "Stopped", "Idle"], 20)
    s, j, _ = cell.command("Calibrate", token=cell.token)
    check(s == 200 and j["verdict"] == "ok" and "next Start" in j["text"], "Calibrate with the token: " + j["text"])
    s, j, _ = cell.command("CalibrationRollback", token=cell.token)
    check(s == 409 and "under way" in j["text"], "a rollback while a calibration is asked for: 409, " + j["text"])
    journal = cell.journal_with(["Calibrate from hmi 127.0.0.1:", "CalibrationRollback from hmi 127.0.0.1:"])
    check("Calibrate from hmi 127.0.0.1:" in journal and "CalibrationRollback from hmi 127.0.0.1:" in journal,
          "both journaled with source hmi")


def main():
    cell = Cell(sys.argv[1], sys.argv[2])
    try:
        page(cell)
        unauthorised(cell)
        limits(cell)
        cycle(cell)
        calibration_commands(cell)
    except Exception:
        print(open(cell.dir + "/sim.log").read()[-3000:])
        raise
    finally:
        rc = cell.stop()
    check(rc == 0, "ovicut sim ends on SIGINT with exit 0")


if __name__ == "__main__":
    main()
