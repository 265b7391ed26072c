"""What the server benchmarks share: starting `vam serve` on a free port, stopping it with
SIGTERM, reading its memory from /proc, and latency percentiles."""

import http.client
import json
import math
import signal
import subprocess
import sys


def start_server(vam, args):
    """`vam serve --port 0 ARGS`; returns (process, host, port) once it printed its URL."""
    server = subprocess.Popen([vam, "serve", "--port", "0", *args], stdout=subprocess.PIPE, text=True)
    url = server.stdout.readline().strip()
    if not url.startswith("http://"):
        server.kill()
        sys.exit(f"vam serve printed no URL (got {url!r})")
    host, port = url[len("http://"):].rstrip("/").rsplit(":", 1)
    return server, host, int(port)


def stop_server(server, timeout_s):
    """SIGTERM, then the exit status, or "hung" (and a kill) after timeout_s."""
    server.send_signal(signal.SIGTERM)
    try:
        return server.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        server.kill()
        return "hung"


def status_mb(pid, key="VmRSS"):
    """A size from /proc/PID/status (VmRSS, VmHWM, ...) in MB; None when it cannot be read."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def percentile(sorted_values, q):
    """Nearest-rank percentile of a sorted list (q in [0, 100]); None for an empty one."""
    if not sorted_values:
        return None
    rank = max(1, math.ceil(q / 100.0 * len(sorted_values)))
    return sorted_values[rank - 1]


def latency_summary(latencies_s, quantiles=(50, 90, 99), digits=3):
    """{"count", "p50_ms", ..., "max_ms"} of latencies in seconds."""
    v = sorted(t * 1000.0 for t in latencies_s)
    if not v:
        return {"count": 0}
    out = {"count": len(v)}
    for q in quantiles:
        out[f"p{q}_ms"] = round(percentile(v, q), digits)
    out["max_ms"] = round(v[-1], digits)
    return out


def report(doc, check, failure):
    """Prints the JSON document; with --check and a failure (a message, or "" for none)
    says it on stderr and returns 1, else 0: the benchmark's exit status."""
    print(json.dumps(doc, indent=1))
    if check and failure:
        print(f"FAIL: {failure}", file=sys.stderr)
        return 1
    return 0


def exchange(conn, host, port, timeout_s, method, path, body, headers):
    """One request on a kept-alive connection (opened when conn is None). Returns
    (conn, status, data, error): conn is None once the server closed it or it failed;
    error is the failure's repr, or None."""
    try:
        if conn is None:
            conn = http.client.HTTPConnection(host, port, timeout=timeout_s)
        conn.request(method, path, body=body, headers=headers)
        response = conn.getresponse()
        data = response.read()
        if response.will_close:
            conn.close()
            conn = None
        return conn, response.status, data, None
    except (OSError, http.client.HTTPException) as e:
        if conn is not None:
            conn.close()
        return None, None, b"", repr(e)
