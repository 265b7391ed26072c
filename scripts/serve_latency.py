#!/usr/bin/env python3
"""Latency of `vam serve` (docs/serve.md): median time of an indices request of one pose in
all eight modes, and of a 200-node map, over keep-alive connections of five requests
each (a new connection now and then, as a page's connections come and go).

Usage: scripts/serve_latency.py URL   e.g. http://127.0.0.1:8080/"""

import http.client
import statistics
import sys
import time
import urllib.parse


def median_ms(host, port, path, body, n):
    times, conn = [], None
    for k in range(n):
        if k % 5 == 0:
            conn = http.client.HTTPConnection(host, port, timeout=30)
        t = time.perf_counter()
        conn.request("POST" if body else "GET", path, body=body, headers={"Content-Type": "application/json"})
        response = conn.getresponse()
        response.read()
        assert response.status == 200, (path, response.status)
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1000


def main():
    url = urllib.parse.urlparse(sys.argv[1])
    host, port = url.hostname, url.port or 80
    one_pose = median_ms(host, port, "/api/indices", b'{"poses": [[5, 2.9, 10]], "mode": 0}', 100)
    grid = median_ms(host, port, "/api/map?phi_deg=10&grid=200", None, 20)
    print(f"POST /api/indices, one pose, mode 0: median {one_pose:.3f} ms over 100 requests")
    print(f"GET /api/map?phi_deg=10&grid=200: median {grid:.1f} ms over 20 requests")


if __name__ == "__main__":
    main()
