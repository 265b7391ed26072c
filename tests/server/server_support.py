"""What the `vam serve` tests share: a tally of checks that reports every failure and
runs on, a server started on a free loopback port, and one JSON request. Standard
library only."""

import json
import subprocess
import urllib.error
import urllib.request


class Tally:
    """Checks that record a failure and go on, so that one run reports all of them."""

    def __init__(self):
        self.count = 0
        self.failures = []

    def check(self, condition, what):
        self.count += 1
        if not condition:
            self.failures.append(what)
            print("FAIL:", what, flush=True)
        return condition

    def summary(self):
        """Prints the tally; the process's exit status (1 after any failure)."""
        print(f"{self.count - len(self.failures)} of {self.count} checks passed", flush=True)
        return 1 if self.failures else 0


def start_server(vam, *extra):
    """(process, base URL) of `vam serve --port 0` with `extra` flags, once it listens."""
    proc = subprocess.Popen([vam, "serve", "--port", "0", *extra], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    url = proc.stdout.readline().strip()
    if not url.startswith("http://127.0.0.1:"):
        proc.kill()
        raise AssertionError(f"vam serve printed {url!r}, stderr: {proc.stderr.read()}")
    return proc, url.rstrip("/")


def request(base, path, body=None, method=None, raw=None):
    """(status, parsed JSON or text) of one request; `body` is sent as JSON, `raw` as is."""
    data = raw if raw is not None else (json.dumps(body).encode() if body is not None else None)
    req = urllib.request.Request(base + path, data=data, method=method,
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            status, text = r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        status, text = e.code, e.read().decode()
    try:
        return status, json.loads(text)
    except ValueError:
        return status, text
