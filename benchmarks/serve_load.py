#!/usr/bin/env python3
"""Load test of `vam serve` (docs/serve.md): N requests from C concurrent clients against
127.0.0.1, mixing what a page asks: indices of one pose in all eight modes (a drag
update), indices of 50 poses, maps of 100 and 200 nodes at varied phi, and plans of the
demonstration query. Each client keeps a connection alive as a browser does (the server
closes it after 100 requests or 5 s idle; the client then opens a new one).

It starts the server itself (`vam serve --port 0`, plus any --serve-arg), records every
request's latency and status, reads the server's peak resident size (VmHWM) before and
after, stops the server with SIGTERM and prints one JSON document: latency percentiles
(p50, p90, p99, max, in ms) overall and per kind, request counts, errors (any status
but 200, or a failed connection) with a few examples, the server's exit status and its
memory. With --check the exit status is 1 on any error, a server that does not exit 0,
or a peak resident size over --max-rss-mb.

Usage: benchmarks/serve_load.py --vam build/vam [--requests 2000] [--clients 32]
       [--plan-iterations 300] [--serve-arg=--roadmap --serve-arg=FILE] [--check]
Standard library only."""

import argparse
import json
import os
import sys
import threading
import time

from serve_common import exchange, latency_summary, report, start_server, status_mb, stop_server

DEMO_START, DEMO_GOAL = [4.2, 0.25, 10.0], [7.65, 3.6, 10.0]


def request_mix(n, plan_iterations):
    """The k-th request as (kind, method, path, body): 10 in 20 one-pose indices,
    3 in 20 fifty-pose indices, 4 in 20 maps (3 at 100 nodes, 1 at 200), 3 in 20 plans."""
    out = []
    for k in range(n):
        slot, phi = k % 20, (k * 7) % 41 - 20
        if slot < 10:
            x, y = 4.0 + 0.2 * (k % 11), 2.0 + 0.15 * (k % 13)
            out.append(("indices_1", "POST", "/api/indices",
                        json.dumps({"poses": [[x, y, phi]], "mode": 0})))
        elif slot < 13:
            poses = [[3.0 + 0.1 * i, 1.0 + 0.08 * i, phi] for i in range(50)]
            out.append(("indices_50", "POST", "/api/indices", json.dumps({"poses": poses, "mode": 0})))
        elif slot < 17:
            grid = 200 if slot == 16 else 100
            out.append((f"map_{grid}", "GET", f"/api/map?phi_deg={phi}&grid={grid}", None))
        else:
            body = {"start": DEMO_START, "goal": DEMO_GOAL, "seed": k + 1}
            if plan_iterations > 0:
                body["iterations"] = plan_iterations
            out.append(("plan", "POST", "/api/plan", json.dumps(body)))
    return out


def run_client(host, port, items, results, timeout_s):
    conn = None
    for kind, method, path, body in items:
        t0 = time.perf_counter()
        conn, status, data, detail = exchange(conn, host, port, timeout_s, method, path, body,
                                              {"Content-Type": "application/json"})
        try:
            if detail is None and status != 200:
                detail = data[:200].decode(errors="replace")
            elif detail is None and kind == "plan" and json.loads(data).get("status") != "solved":
                detail = "plan not solved"
        except ValueError as e:
            detail = repr(e)
        results.append((kind, time.perf_counter() - t0, status, detail or ""))
    if conn is not None:
        conn.close()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vam", required=True, help="path to the vam program")
    ap.add_argument("--requests", type=int, default=2000)
    ap.add_argument("--clients", type=int, default=32)
    ap.add_argument("--plan-iterations", type=int, default=300,
                    help="planner iterations per plan (a work budget: no clock); 0: the default time")
    ap.add_argument("--serve-arg", action="append", default=[], help="extra argument to vam serve")
    ap.add_argument("--timeout", type=float, default=60.0, help="per-request socket timeout, s")
    ap.add_argument("--max-rss-mb", type=float, default=400.0, help="with --check: the server's peak RSS bound")
    ap.add_argument("--check", action="store_true", help="exit 1 on any failed request")
    a = ap.parse_args()
    for name in ("requests", "clients"):
        if getattr(a, name) < 1:
            ap.error(f"--{name} must be at least 1")

    server, host, port = start_server(a.vam, a.serve_arg)
    rss_idle = status_mb(server.pid, "VmHWM")

    items = request_mix(a.requests, a.plan_iterations)
    results, threads = [], []
    t0 = time.perf_counter()
    for c in range(a.clients):
        threads.append(threading.Thread(target=run_client,
                                        args=(host, port, items[c::a.clients], results, a.timeout)))
        threads[-1].start()
    for t in threads:
        t.join()
    wall = time.perf_counter() - t0
    alive = server.poll() is None
    rss_peak = status_mb(server.pid, "VmHWM") if alive else None
    exit_code = stop_server(server, 20)

    errors = [(kind, status, detail) for kind, _, status, detail in results if status != 200 or detail]
    kinds = sorted({r[0] for r in results})
    doc = {
        "requests": len(results), "clients": a.clients, "plan_iterations": a.plan_iterations,
        "serve_args": a.serve_arg, "wall_s": round(wall, 3), "requests_per_s": round(len(results) / wall, 1),
        "errors": len(errors), "error_examples": errors[:5], "server_alive_after_load": alive,
        "server_exit": exit_code, "server_peak_rss_mb_idle": rss_idle, "server_peak_rss_mb": rss_peak,
        "load_1min": os.getloadavg()[0],
        "all": latency_summary([r[1] for r in results]),
        "by_kind": {k: latency_summary([r[1] for r in results if r[0] == k]) for k in kinds},
    }
    bad = errors or not alive or exit_code != 0 or rss_peak is None or rss_peak > a.max_rss_mb
    return report(doc, a.check,
                  bad and f"{len(errors)} errors, server alive {alive}, exit {exit_code}, peak RSS {rss_peak} MB")


if __name__ == "__main__":
    sys.exit(main())
