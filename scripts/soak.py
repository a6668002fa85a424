#!/usr/bin/env python3
"""Soak (issue 10, "Load and soak"): the real server on the simulated rig for a long while, MJPEG
and SSE clients coming and going, the status polled, its resident memory and open file
descriptors sampled from /proc. 127.0.0.1 only; every loop is bounded by the duration.

Usage: scripts/soak.py --server build/vergence-server [--seconds 600] [--seed 10]
                       [--csv FILE] [--check all|fds]

The clients (each a thread, with its own random generator made from the seed, so a run's pattern
of arrivals, durations and URLs is the same every time; only the timing of the machine varies):
  - stream slots: connect to a stream (left, right or stereo, some with quality, width, fps or
    overlay options, so that several JPEG option sets come and go), read it for 1-20 s, hang up;
    one session in eight stops reading first (a stalled viewer: 1-3 s, which the server must
    ride out, or 6-8 s, beyond http.idle_timeout_s, after which it may drop the client once its
    writes time out, and then must free its place), one in eight hangs up before reading;
  - event slots: read /api/events for 1-20 s, hang up;
  - one poller: GET /api/status five times a second, a new connection each time.
Slots idle 0.2-5 s between sessions. At most STREAM_SLOTS and EVENT_SLOTS clients at once, below
the server's caps (http.max_stream_clients 64, 16 event clients), so no refusal is expected.

Pass (--check all):
  - no client failed (every answer 200 with the expected content type, no connection error);
  - the file descriptors come back to their count before the first client, within FD_SETTLE_S
    after the last one left;
  - resident memory is flat after the first minute (the pool's threads, glibc's per-thread arenas
    and the JPEG caches fill during it): over the samples from 60 s to the end of the clients,
    the least-squares slope is under RSS_SLOPE_MB_PER_MIN and the last sample is within
    RSS_END_DRIFT_MB of the first one at or after 60 s. Why these numbers: a 640x480 stereo frame
    is 0.9 MB per eye raw and ~40 kB as JPEG, and the clients open about one session a second;
    a leak of one JPEG per session is ~2.4 MB a minute, of one raw eye image per minute 0.9 MB a
    minute, so 0.5 MB/min catches either, while the allocator's own noise (arenas trimmed and
    regrown as clients come and go) measured well under it (README, "Soak"). The end drift
    catches a step that a slope over noisy samples can hide; 8 MB is under ten raw eye images.
  - the heap in use (malloc's own figure, from the server's /metrics) has the same slope bound:
    a resident size that moves while it stays flat is the allocator, a heap that grows is a leak.
--check fds (the short ctest variant): the failures and the descriptors only; a short run has no
flat minute to judge memory by.
Prints a table of the samples and writes them as CSV (default BUILD/soak/soak.csv beside the
server binary).
"""
import argparse
import csv
import json
import os
import random
import re
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

STREAM_SLOTS = 12
EVENT_SLOTS = 6
POLL_INTERVAL_S = 0.2
SAMPLE_EVERY_S = 5.0
FLAT_AFTER_S = 60.0
RSS_SLOPE_MB_PER_MIN = 0.5
RSS_END_DRIFT_MB = 8.0
IDLE_TIMEOUT_S = 5.0  # the server's http.idle_timeout_s default: a write blocked this long fails
FD_SETTLE_S = 20.0  # a stalled stream's write times out after IDLE_TIMEOUT_S

STREAM_PATHS = [
    "/stream/left.mjpg", "/stream/right.mjpg", "/stream/stereo.mjpg",
    "/stream/left.mjpg?quality=50", "/stream/right.mjpg?width=320", "/stream/left.mjpg?fps=5",
    "/stream/stereo.mjpg?overlay=1", "/?action=stream",
]

SERVER_CONFIG = {
    "http": {"bind": "127.0.0.1", "port": 0},
    "cameras": {"left": "sim", "right": "sim", "width": 640, "height": 480, "fps": 30},
    "servos": {"device": "sim", "on_exit": "neutral"},
    "control": {"mode": "geometric"},
    "sim": {"realtime": True, "target": {"motion": "circle", "position_mm": [0, 0, 700], "speed_mm_s": 80}},
}


class Tally:
    """What the clients did, counted across their threads."""

    def __init__(self):
        self.lock = threading.Lock()
        self.counts = {"stream_sessions": 0, "event_sessions": 0, "polls": 0, "failures": 0, "stalled_dropped": 0}
        self.open_streams = 0
        self.open_events = 0
        self.failure_notes = []

    def add(self, key, n=1):
        with self.lock:
            self.counts[key] += n

    def opened(self, kind, delta):
        with self.lock:
            if kind == "stream":
                self.open_streams += delta
            else:
                self.open_events += delta

    def fail(self, what):
        with self.lock:
            self.counts["failures"] += 1
            if len(self.failure_notes) < 20:
                self.failure_notes.append(what)


def read_head(sock, deadline):
    """Reads up to the end of the response headers; returns (status, headers text, rest)."""
    data = b""
    while b"\r\n\r\n" not in data:
        if time.monotonic() > deadline:
            raise TimeoutError("no response headers")
        chunk = sock.recv(65536)
        if not chunk:
            raise ConnectionError("closed before the response headers")
        data += chunk
    head, rest = data.split(b"\r\n\r\n", 1)
    text = head.decode("latin-1")
    status = int(text.split(" ", 2)[1])
    return status, text, rest


def long_lived_session(port, path, kind, seconds, stall_s, tally, stop):
    """One stream or event client: connect, check the answer, read for `seconds`, hang up."""
    expected = "multipart/x-mixed-replace" if kind == "stream" else "text/event-stream"
    marker = b"--vergenceframe" if kind == "stream" else b"event: status"
    sock = socket.create_connection(("127.0.0.1", port), timeout=5)
    tally.opened(kind, 1)
    try:
        sock.sendall(f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode())
        status, headers, rest = read_head(sock, time.monotonic() + 5)
        if status != 200 or expected not in headers:
            tally.fail(f"{path}: {status} {headers.splitlines()[0]}")
            return
        if stall_s > 0:
            stop.wait(stall_s)  # the server's writes fill the socket buffers meanwhile
        seen, tail = rest.count(marker), rest[-len(marker):]
        end = time.monotonic() + seconds
        sock.settimeout(1.0)
        while time.monotonic() < end and not stop.is_set():
            try:
                chunk = sock.recv(65536)
            except socket.timeout:
                continue
            if not chunk:
                if stall_s > IDLE_TIMEOUT_S:
                    tally.add("stalled_dropped")  # as designed: its writes timed out while it slept
                else:
                    tally.fail(f"{path}: the server ended the {kind} after {seen} parts (stalled {stall_s:.1f} s)")
                return
            seen += (tail + chunk).count(marker)
            tail = chunk[-len(marker):]
        # Read for as long as it really did: the soak's end stops a session that has just begun.
        read_s = time.monotonic() - (end - seconds)
        if seen == 0 and read_s >= 2:
            tally.fail(f"{path}: no {kind} part in {read_s:.1f} s")
    finally:
        sock.close()
        tally.opened(kind, -1)


def slot(port, kind, rng, tally, stop):
    """A place for one client at a time: sessions one after another until `stop`."""
    while not stop.is_set():
        if stop.wait(rng.uniform(0.2, 5.0)):
            return
        seconds = rng.uniform(1.0, 20.0)
        path = rng.choice(STREAM_PATHS) if kind == "stream" else "/api/events"
        roll = rng.random()
        stall_s = 0.0
        if kind == "stream" and roll < 0.125:
            stall_s = rng.uniform(1.0, 3.0) if roll < 0.0625 else rng.uniform(6.0, 8.0)
        try:
            if kind == "stream" and roll > 0.875:
                # Hangs up before reading anything: the server finds out on its next write.
                with socket.create_connection(("127.0.0.1", port), timeout=5) as sock:
                    sock.sendall(f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n".encode())
            else:
                long_lived_session(port, path, kind, seconds, stall_s, tally, stop)
            tally.add("stream_sessions" if kind == "stream" else "event_sessions")
        except (OSError, ValueError) as error:
            tally.fail(f"{path}: {error!r}")


def poller(port, tally, stop):
    url = f"http://127.0.0.1:{port}/api/status"
    while not stop.wait(POLL_INTERVAL_S):
        try:
            with urllib.request.urlopen(url, timeout=5) as answer:
                body = json.loads(answer.read())
                if answer.status != 200 or "loop_hz" not in body:
                    tally.fail(f"/api/status: {answer.status}")
            tally.add("polls")
        except (OSError, ValueError) as error:
            tally.fail(f"/api/status: {error!r}")


def proc_sample(pid):
    """(VmRSS in MB, open file descriptors, threads, (RssAnon, RssFile) in MB) of the server
    process: anonymous pages are the heaps, stacks and buffers; file pages are the program's and
    libraries' code and data, touched for the first time when a path first runs."""
    with open(f"/proc/{pid}/status") as status:
        fields = dict(line.split(":", 1) for line in status if ":" in line)
    kb = lambda name: int(fields[name].split()[0]) / 1024.0 if name in fields else None
    threads = int(fields["Threads"])
    return kb("VmRSS"), len(os.listdir(f"/proc/{pid}/fd")), threads, (kb("RssAnon"), kb("RssFile"))


def rounded(mb):
    """A reading to two decimals, or None where the kernel does not give it (RssAnon and
    RssFile are Linux 4.5 and later)."""
    return None if mb is None else round(mb, 2)


def heap_sample(port):
    """(heap in use, heap kept free) in MB from the server's /metrics; None when unreadable."""
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/metrics", timeout=5) as answer:
            text = answer.read().decode()
    except OSError:
        return None, None
    values = dict(re.findall(r"^(vergence_heap_\w+_bytes) (\S+)$", text, re.M))
    mb = lambda name: round(float(values[name]) / 2**20, 2) if name in values else None
    return mb("vergence_heap_in_use_bytes"), mb("vergence_heap_free_bytes")


def least_squares_slope(xs, ys):
    n = len(xs)
    mean_x, mean_y = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mean_x) ** 2 for x in xs)
    return sum((x - mean_x) * (y - mean_y) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0


def start_server(binary, work):
    config = os.path.join(work, "config.json")
    with open(config, "w") as out:
        json.dump(SERVER_CONFIG, out)
    log = open(os.path.join(work, "server.log"), "w")
    server = subprocess.Popen([binary, "--config", config, "--port", "0"], stdout=subprocess.PIPE,
                              stderr=log, text=True, cwd=work)
    deadline = time.monotonic() + 30
    port = None
    for line in server.stdout:  # the server says where it listens, then nothing more matters
        match = re.search(r"listening on http://127\.0\.0\.1:(\d+)", line)
        if match:
            port = int(match.group(1))
            break
        if time.monotonic() > deadline:
            break
    if port is None:
        server.kill()
        sys.exit("soak: the server did not say where it listens")
    threading.Thread(target=lambda: server.stdout.read(), daemon=True).start()  # keep the pipe drained
    for _ in range(300):
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/status", timeout=2) as answer:
                if json.loads(answer.read()).get("frame", 0) > 0:
                    return server, port
        except OSError:
            pass
        time.sleep(0.1)
    server.kill()
    sys.exit("soak: no processed frame within 30 s")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--server", required=True)
    parser.add_argument("--seconds", type=float, default=float(os.environ.get("SOAK_SECONDS", 600)))
    parser.add_argument("--seed", type=int, default=10)
    parser.add_argument("--csv")
    parser.add_argument("--check", choices=["all", "fds"], default="all")
    args = parser.parse_args()
    binary = os.path.abspath(args.server)
    csv_path = args.csv or os.path.join(os.path.dirname(binary), "soak", "soak.csv")
    os.makedirs(os.path.dirname(os.path.abspath(csv_path)), exist_ok=True)

    with tempfile.TemporaryDirectory(prefix="vergence-soak-") as work:
        server, port = start_server(binary, work)
        try:
            ok = soak(server.pid, port, args, csv_path)
        finally:
            server.terminate()
            try:
                server.wait(timeout=20)
            except subprocess.TimeoutExpired:
                server.kill()
        if server.returncode not in (0, None):
            print(f"soak: the server exited with {server.returncode}")
            ok = False
    return 0 if ok else 1


def soak(pid, port, args, csv_path):
    time.sleep(1.0)  # start-up's own descriptors (camera threads, the pool) are open by now
    _, start_fds, _, _ = proc_sample(pid)
    tally, stop = Tally(), threading.Event()
    master = random.Random(args.seed)
    threads = [threading.Thread(target=poller, args=(port, tally, stop))]
    for kind, count in (("stream", STREAM_SLOTS), ("event", EVENT_SLOTS)):
        for _ in range(count):
            rng = random.Random(master.getrandbits(64))
            threads.append(threading.Thread(target=slot, args=(port, kind, rng, tally, stop)))
    t0 = time.monotonic()
    for thread in threads:
        thread.start()

    rows = []
    header = ("t_s", "rss_mb", "fds", "threads", "streams_open", "events_open", "stream_sessions",
              "event_sessions", "polls", "failures", "heap_mb", "heap_free_mb", "anon_mb", "file_mb")

    def sample(phase):
        rss_mb, fds, nthreads, (anon_mb, file_mb) = proc_sample(pid)
        heap_mb, heap_free_mb = heap_sample(port)
        with tally.lock:
            row = (round(time.monotonic() - t0, 1), round(rss_mb, 2), fds, nthreads, tally.open_streams,
                   tally.open_events, tally.counts["stream_sessions"], tally.counts["event_sessions"],
                   tally.counts["polls"], tally.counts["failures"], heap_mb, heap_free_mb,
                   rounded(anon_mb), rounded(file_mb))
        rows.append((phase,) + row)
        print(("%-7s" + " %8s" * len(row)) % ((phase,) + row), flush=True)

    print(("%-7s" + " %8s" * len(header)) % (("phase",) + header))
    print(f"soak: {args.seconds:.0f} s, seed {args.seed}, server pid {pid} on port {port}, {start_fds} fds before the clients")
    sample("start")
    next_sample = SAMPLE_EVERY_S
    while time.monotonic() - t0 < args.seconds:
        time.sleep(max(0.0, min(next_sample, args.seconds) - (time.monotonic() - t0)))
        if time.monotonic() - t0 >= next_sample:
            sample("load")
            next_sample += SAMPLE_EVERY_S
    stop.set()
    for thread in threads:
        thread.join(timeout=30)
    clients_left = time.monotonic()
    sample("left")
    end_fds = rows[-1][3]
    while end_fds != start_fds and time.monotonic() - clients_left < FD_SETTLE_S:
        time.sleep(1.0)
        end_fds = proc_sample(pid)[1]
    sample("settled")

    with open(csv_path, "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(("phase",) + header)
        writer.writerows(rows)

    checks = []
    failures = tally.counts["failures"]
    checks.append((f"client failures: {failures} (= 0)", failures == 0))
    checks.append((f"fds: {start_fds} before the clients, {end_fds} after they left (equal)", end_fds == start_fds))
    flat = [(r[1], r[2]) for r in rows if r[0] == "load" and r[1] >= FLAT_AFTER_S]
    if args.check == "all":
        if len(flat) < 3:
            checks.append((f"rss: too few samples after {FLAT_AFTER_S:.0f} s to judge (run longer)", False))
        else:
            slope = least_squares_slope([t / 60.0 for t, _ in flat], [m for _, m in flat])
            drift = flat[-1][1] - flat[0][1]
            peak = max(m for _, m in flat)
            checks.append((f"rss slope from {FLAT_AFTER_S:.0f} s: {slope:+.3f} MB/min (< {RSS_SLOPE_MB_PER_MIN})",
                           slope < RSS_SLOPE_MB_PER_MIN))
            checks.append((f"rss at the end {flat[-1][1]:.1f} MB vs {flat[0][1]:.1f} MB at {flat[0][0]:.0f} s: "
                           f"{drift:+.1f} MB (within {RSS_END_DRIFT_MB}), peak {peak:.1f} MB", abs(drift) <= RSS_END_DRIFT_MB))
            # The heap the program holds, by the same measure: what tells a leak from the
            # allocator's retention when the resident size alone moves.
            heap = [(r[1], r[11]) for r in rows if r[0] == "load" and r[1] >= FLAT_AFTER_S and r[11] is not None]
            if len(heap) >= 3:
                heap_slope = least_squares_slope([t / 60.0 for t, _ in heap], [m for _, m in heap])
                checks.append((f"heap in use from {FLAT_AFTER_S:.0f} s: {heap[0][1]:.1f} -> {heap[-1][1]:.1f} MB, "
                               f"slope {heap_slope:+.3f} MB/min (< {RSS_SLOPE_MB_PER_MIN})",
                               heap_slope < RSS_SLOPE_MB_PER_MIN))
            else:
                checks.append(("heap in use: /metrics gave too few samples", False))
    print(f"soak: {tally.counts['stream_sessions']} stream sessions ({tally.counts['stalled_dropped']} stalled past the "
          f"idle timeout and dropped, as designed), {tally.counts['event_sessions']} event sessions, "
          f"{tally.counts['polls']} status polls; samples in {csv_path}")
    for note in tally.failure_notes:
        print(f"  failure: {note}")
    for text, passed in checks:
        print(f"{text} {'PASS' if passed else 'FAIL'}")
    return all(passed for _, passed in checks)


if __name__ == "__main__":
    sys.exit(main())
