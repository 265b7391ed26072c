#!/usr/bin/env python3
"""Soak test of `vam serve` (docs/serve.md): M minutes of mixed requests from C clients
against 127.0.0.1, with what a page asks (indices of one and of 50 poses, maps of 100,
200 and 1001 nodes, maps and plans with an edited scene, timed plans and plans of an
iteration budget, the documents and the page) and what it must refuse (bad JSON, a
path not served, OPTIONS, a text/plain POST, a foreign Host, a chunked body over
--max-body, the largest indices request), plus slow clients trickling their requests
byte by byte. Each client draws its requests from its own seeded generator and keeps
its connection alive as a browser does.

It starts the server itself (`vam serve --port 0`, plus any --serve-arg), samples its
resident size (VmRSS) every 0.5 s, stops it with SIGTERM at the end and prints one JSON
document: every status counted, overall and per kind, latency percentiles per kind,
connection errors, the resident size (idle at the start, peak of the samples, VmHWM,
at the end), and the server's exit status and how long it took. With --check the exit
status is 1 on a status a kind should not get (e.g. a plan that is neither 200 nor 503
busy), a connection error, a server that does not exit 0, or a peak over --max-rss-mb.

Usage: benchmarks/serve_soak.py --vam build/vam [--minutes 0.5] [--clients 16]
       [--tricklers 2] [--serve-arg=--threads --serve-arg=32] [--check]
The 30-minute soak: benchmarks/serve_soak.py --vam build/vam --minutes 30
Standard library only."""

import argparse
import http.client
import json
import os
import random
import select
import socket
import sys
import threading
import time

from serve_common import exchange, latency_summary, report, start_server, status_mb, stop_server

DEMO_START, DEMO_GOAL = [4.2, 0.25, 10.0], [7.65, 3.6, 10.0]
SCENE = {"obstacles": [{"circle": {"center": [2.0, 6.0], "radius": 0.3}},
                       {"polygon": [[1.0, 6.5], [2.0, 6.5], [1.5, 7.2]]}]}
BIG_POSES = [[3 + 0.0004 * i, 2 + 0.0003 * i, 10] for i in range(10000)]

# kind: (weight, statuses it may get). A plan may be 503 while another runs past
# --plan-wait; a large request may be 503 while others hold the memory budget.
KINDS = {
    "indices_1": (300, {200}), "indices_50": (100, {200}), "indices_10000": (5, {200, 503}),
    "map_100": (150, {200}), "map_200": (50, {200}), "map_1001": (5, {200, 503}),
    "map_post_scene": (40, {200}), "plan_time": (25, {200, 503}), "plan_iterations": (40, {200, 503}),
    "plan_scene": (15, {200, 503}), "geometry": (40, {200}), "page": (30, {200}),
    "bad_json": (30, {400}), "not_found": (20, {404}), "options": (20, {405}), "text_plain": (20, {415}),
    "foreign_host": (20, {403}), "chunked_too_large": (10, {413}),
}
TRICKLE_STATUSES = {408}


def draw(rng, k):
    """The k-th request of a client: (kind, method, path, body bytes or None, extra headers)."""
    total = sum(w for w, _ in KINDS.values())
    r = rng.uniform(0, total)
    for kind, (weight, _) in KINDS.items():
        r -= weight
        if r <= 0:
            break
    phi = rng.randint(-20, 20)
    js = lambda doc: json.dumps(doc).encode()
    if kind == "indices_1":
        return kind, "POST", "/api/indices", js({"poses": [[rng.uniform(4, 6), rng.uniform(2, 4), phi]]}), {}
    if kind == "indices_50":
        x, y = rng.uniform(3, 5), rng.uniform(1, 3)
        return kind, "POST", "/api/indices", js({"poses": [[x + 0.05 * i, y + 0.04 * i, phi] for i in range(50)]}), {}
    if kind == "indices_10000":
        return kind, "POST", "/api/indices", js({"poses": BIG_POSES}), {}
    if kind in ("map_100", "map_200", "map_1001"):
        return kind, "GET", f"/api/map?phi_deg={phi}&grid={kind[4:]}", None, {}
    if kind == "map_post_scene":
        return kind, "POST", "/api/map", js({"phi_deg": phi, "grid": 100, "scene": SCENE}), {}
    if kind == "plan_time":
        return kind, "POST", "/api/plan", js({"start": DEMO_START, "goal": DEMO_GOAL, "time": 0.5, "seed": k + 1}), {}
    if kind == "plan_iterations":
        return kind, "POST", "/api/plan", js({"start": DEMO_START, "goal": DEMO_GOAL, "iterations": 300,
                                              "seed": k + 1}), {}
    if kind == "plan_scene":
        return kind, "POST", "/api/plan", js({"start": DEMO_START, "goal": DEMO_GOAL, "iterations": 300,
                                              "seed": k + 1, "scene": SCENE}), {}
    if kind == "geometry":
        return kind, "GET", "/api/geometry", None, {}
    if kind == "page":
        return kind, "GET", "/", None, {}
    if kind == "bad_json":
        return kind, "POST", "/api/indices", b'{"poses": [[1, 2', {}
    if kind == "not_found":
        return kind, "GET", "/api/nothing", None, {}
    if kind == "options":
        return kind, "OPTIONS", "/api/plan", None, {}
    if kind == "text_plain":
        return kind, "POST", "/api/plan", js({"start": DEMO_START, "goal": DEMO_GOAL}), {"Content-Type": "text/plain"}
    if kind == "foreign_host":
        return kind, "GET", "/api/geometry", None, {"Host": "rebind.example"}
    return kind, "POST", "/api/indices", None, {}  # chunked_too_large: sent raw


def chunked_too_large(port, timeout_s):
    """A chunked body of up to 8 MB in 64 KB chunks; the status the server answered."""
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout_s)
    try:
        s.sendall(b"POST /api/indices HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                  b"Transfer-Encoding: chunked\r\n\r\n")
        block = b"%x\r\n" % 65536 + b" " * 65536 + b"\r\n"
        for _ in range(128):
            s.sendall(block)
    except OSError:
        pass
    reply = b""
    try:
        while not reply.endswith(b"}") and len(reply) < 65536:
            part = s.recv(65536)
            if not part:
                break
            reply += part
    except OSError:
        pass
    s.close()
    text = reply.decode(errors="replace")
    return int(text.split(" ", 2)[1]) if text.startswith("HTTP/1.1 ") else None


def run_client(port, seed, until, results, timeout_s):
    rng = random.Random(seed)
    conn, k = None, 0
    while time.monotonic() < until:
        kind, method, path, body, extra = draw(rng, seed * 1000003 + k)
        k += 1
        t0 = time.perf_counter()
        if kind == "chunked_too_large":
            try:
                status, detail = chunked_too_large(port, timeout_s), ""
            except (OSError, http.client.HTTPException) as e:
                status, detail = None, repr(e)
        else:
            headers = {"Content-Type": "application/json"} if body is not None else {}
            headers.update(extra)
            conn, status, data, detail = exchange(conn, "127.0.0.1", port, timeout_s, method, path, body, headers)
            if detail is None:
                detail = data[:200].decode(errors="replace") if status not in KINDS[kind][1] else ""
        results.append((kind, time.perf_counter() - t0, status, detail))
    if conn is not None:
        conn.close()


def run_trickler(port, until, results):
    """Requests sent a byte every 0.5 s: each must be cut with 408 (--request-timeout)."""
    while time.monotonic() < until:
        t0 = time.perf_counter()
        status, detail = None, ""
        try:
            s = socket.create_connection(("127.0.0.1", port), timeout=60)
            s.sendall(b"POST /api/indices HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                      b"Content-Length: 100000\r\n\r\n")
            reply = b""
            try:
                while not reply and time.monotonic() < until + 60:
                    s.sendall(b" ")
                    if select.select([s], [], [], 0.5)[0]:
                        reply = s.recv(4096)
            except OSError:
                pass
            reply = reply.decode(errors="replace")
            s.close()
            status = int(reply.split(" ", 2)[1]) if reply.startswith("HTTP/1.1 ") else None
            if status not in TRICKLE_STATUSES:
                detail = reply[:200]
        except OSError as e:
            detail = repr(e)
        results.append(("trickle", time.perf_counter() - t0, status, detail))


def latency(values):
    summary = latency_summary(values, quantiles=(50, 99), digits=2)
    summary.pop("count")
    return summary if summary else {}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vam", required=True, help="path to the vam program")
    ap.add_argument("--minutes", type=float, default=0.5)
    ap.add_argument("--clients", type=int, default=16)
    ap.add_argument("--tricklers", type=int, default=2, help="clients trickling their requests (each holds a thread)")
    ap.add_argument("--serve-arg", action="append", default=[], help="extra argument to vam serve")
    ap.add_argument("--timeout", type=float, default=120.0, help="per-request socket timeout, s")
    ap.add_argument("--max-rss-mb", type=float, default=300.0, help="with --check: the server's peak RSS bound")
    ap.add_argument("--check", action="store_true", help="exit 1 on an unexpected status or a failed connection")
    a = ap.parse_args()
    if not (a.minutes > 0) or a.clients < 1 or a.tricklers < 0:
        ap.error("--minutes must be positive, --clients at least 1, --tricklers at least 0")

    server, _, port = start_server(a.vam, ["--request-timeout", "3", *a.serve_arg])
    rss_idle = status_mb(server.pid)
    samples, sampling = [], threading.Event()

    def sample():
        while not sampling.wait(0.5):
            v = status_mb(server.pid)
            if v is not None:
                samples.append(v)

    sampler = threading.Thread(target=sample)
    sampler.start()
    until = time.monotonic() + 60.0 * a.minutes
    results, threads = [], []
    t0 = time.perf_counter()
    for c in range(a.clients):
        threads.append(threading.Thread(target=run_client, args=(port, c + 1, until, results, a.timeout)))
    for _ in range(a.tricklers):
        threads.append(threading.Thread(target=run_trickler, args=(port, until, results)))
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.perf_counter() - t0
    alive = server.poll() is None
    rss_end, hwm = status_mb(server.pid), status_mb(server.pid, "VmHWM")
    sampling.set()
    sampler.join()
    t_stop = time.perf_counter()
    exit_code = stop_server(server, 30)
    stop_s = time.perf_counter() - t_stop

    statuses, by_kind = {}, {}
    for kind, _, status, _ in results:
        key = str(status) if status is not None else "no answer"
        statuses[key] = statuses.get(key, 0) + 1
        by_kind.setdefault(kind, {}).setdefault(key, 0)
        by_kind[kind][key] += 1
    unexpected = [(kind, status, detail) for kind, _, status, detail in results if detail]
    doc = {
        "minutes": a.minutes, "clients": a.clients, "tricklers": a.tricklers, "serve_args": a.serve_arg,
        "wall_s": round(wall, 1), "requests": len(results), "requests_per_s": round(len(results) / wall, 1),
        "statuses": dict(sorted(statuses.items())),
        "by_kind": {k: dict(sorted(v.items())) for k, v in sorted(by_kind.items())},
        "unexpected": len(unexpected), "unexpected_examples": unexpected[:5],
        "latency": {k: latency([r[1] for r in results if r[0] == k]) for k in sorted(by_kind)},
        "rss_mb": {"idle": rss_idle, "peak_sampled": max(samples) if samples else None, "hwm": hwm, "end": rss_end},
        "server_alive_after_soak": alive, "server_exit": exit_code, "stop_s": round(stop_s, 2),
        "load_1min": os.getloadavg()[0],
    }
    peak = hwm if hwm is not None else float("inf")
    bad = unexpected or not alive or exit_code != 0 or peak > a.max_rss_mb
    return report(doc, a.check,
                  bad and f"{len(unexpected)} unexpected, server alive {alive}, exit {exit_code}, peak {peak} MB")


if __name__ == "__main__":
    sys.exit(main())
