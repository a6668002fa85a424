#!/usr/bin/env python3
"""A head the server knows only through its ports, from the outside, as a user would meet one.

Starts two vergence-server processes: a simulated head with the errors of real hardware
(sim.profile seed-like, a seed, a camera latency its stamps do not show, servos slower than
configured) serving its Maestro on a pseudo-terminal and its cameras as MJPEG; and a server
configured with the nominal values only, driving that head through the pty and the streams.
Then, through the HTTP API alone: depth at a few distances, calibration samples at others,
the fit, and depth again. The truth is read from the head's /api/sim, never given to the
server. Prints each distance's error in percent, and FAIL where the server did not converge
on the new place within the wait.

usage: scripts/foreign-head.py [--server BIN] [--seed N] [--latency-ms MS] [--mode MODE]
                               [--calibrate 300,500,800,1200] [--test 250,400,600,900,1400]
                               [--port P] [--wait-s S]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request


def request(port, method, path, body=None, timeout=60):
    data = json.dumps(body).encode() if body is not None else None
    headers = {"Content-Type": "application/json"} if data else {}
    req = urllib.request.Request(f"http://127.0.0.1:{port}{path}", data=data, method=method,
                                 headers=headers)
    try:
        with urllib.request.urlopen(req, timeout=timeout) as reply:
            return reply.status, json.loads(reply.read() or b"null")
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read() or b"null")


def wait_until_up(port, process):
    for _ in range(300):
        if process.poll() is not None:
            sys.exit(f"the server on port {port} ended at start (exit {process.returncode})")
        try:
            if request(port, "GET", "/api/health", timeout=2)[0] == 200:
                return
        except OSError:
            pass
        time.sleep(0.1)
    sys.exit(f"the server on port {port} did not answer /api/health within 30 s")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--server", default=os.path.join(here, "..", "build", "vergence-server"))
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--latency-ms", type=float, default=150)
    p.add_argument("--mode", default="geometric")
    p.add_argument("--calibrate", default="300,500,800,1200")
    p.add_argument("--test", default="250,400,600,900,1400")
    p.add_argument("--port", type=int, default=18150, help="the head's port; the server's is the next")
    p.add_argument("--wait-s", type=float, default=30, help="how long a place may take to converge")
    args = p.parse_args()
    calibrate = [float(z) for z in args.calibrate.split(",") if z]
    test = [float(z) for z in args.test.split(",") if z]

    folder = tempfile.mkdtemp(prefix="vergence-foreign-head-")
    pty = os.path.join(folder, "maestro")
    joints = ["pan", "tilt", "left", "right"]
    head = {"http": {"port": args.port},
            "cameras": {"left": "sim", "right": "sim", "width": 640, "height": 480, "fps": 30,
                        "hfov_deg": 75.0},
            "servos": {"device": "sim", "joints": {j: {"servo_speed_deg_s": 200} for j in joints}},
            "rig": {"baseline_mm": 100.0}, "control": {"mode": "manual"},
            "sim": {"profile": "seed-like", "seed": args.seed, "realtime": True,
                    "latency_ms": args.latency_ms, "timestamps": "arrival", "maestro_pty": pty,
                    "target": {"motion": "fixed", "position_mm": [0, 0, 600]}}}
    stream = f"http://127.0.0.1:{args.port}/stream"
    server = {"http": {"port": args.port + 1},
              "cameras": {"left": stream + "/left.mjpg", "right": stream + "/right.mjpg",
                          "width": 640, "height": 480, "fps": 30, "hfov_deg": 75.0},
              "servos": {"device": pty}, "rig": {"baseline_mm": 100.0},
              "control": {"mode": args.mode},
              "calibration": {"file": os.path.join(folder, "calibration.json")}}
    for name, config in (("head", head), ("server", server)):
        with open(os.path.join(folder, name + ".json"), "w") as f:
            json.dump(config, f)

    started = []
    try:
        for name in ("head", "server"):
            log = open(os.path.join(folder, name + ".log"), "w")
            process = subprocess.Popen([args.server, "--config", os.path.join(folder, name + ".json")],
                                       stdout=log, stderr=subprocess.STDOUT)
            started.append(process)
            wait_until_up(args.port + len(started) - 1, process)
        port = args.port + 1

        def place(z):
            request(args.port, "PUT", "/api/sim/target",
                    {"position_mm": {"x": 0, "y": 0, "z": z}, "motion": "fixed"})

        def converge(z):
            # On the new place: converged, a depth near it (not the last place's), for ten
            # new frames in a row; then their mean depth against the head's true one.
            place(z)
            begun, calm, last, depths = time.time(), 0, -1, []
            while time.time() - begun < args.wait_s and calm < 10:
                _, s = request(port, "GET", "/api/status")
                depth = s.get("depth_mm")
                on = s.get("converged") and isinstance(depth, (int, float)) and abs(depth - z) < 0.4 * z
                if on and s["frame"] != last:
                    calm += 1
                    depths.append(depth)
                if not on:
                    calm, depths = 0, []
                last = s["frame"]
                time.sleep(0.05)
            _, truth = request(args.port, "GET", "/api/sim")
            if calm < 10:
                return None
            return (sum(depths) / len(depths) - truth["true_depth_mm"]) / truth["true_depth_mm"] * 100

        def report(label):
            errors = [converge(z) for z in test]
            print(f"seed {args.seed}, {args.latency_ms:g} ms, {args.mode}, {label}: " +
                  "  ".join(f"{z / 10:g} cm {'FAIL' if e is None else f'{e:+.2f} %'}"
                            for z, e in zip(test, errors)), flush=True)

        report("uncalibrated")
        for z in calibrate:
            place(z)
            time.sleep(0.3)
            begun = time.time()
            status, body = request(port, "POST", "/api/calibration/samples", {"distance_mm": z})
            print(f"  sample at {z / 10:g} cm: {status} in {time.time() - begun:.1f} s"
                  + ("" if status == 200 else f" {body}"), flush=True)
        status, body = request(port, "POST", "/api/calibration/solve", {})
        if status != 200:
            print(f"  solve: {status} {body}")
        report("calibrated  ")
    finally:
        for process in reversed(started):
            process.terminate()
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()


if __name__ == "__main__":
    main()
