"""`vam serve` under hostile or heavy use (docs/serve.md, "Rules"): a chunked body over
--max-body, a foreign Host, a POST that is not JSON, methods an API path does not take,
an empty --host, clients trickling their requests, a plan whose iterations would outlast
--max-plan-time, SIGTERM during a plan with others queued, the resident size after 30
plans and under concurrent large indices requests.

Usage: test_server_limits.py PATH_TO_VAM [TEST_NAME ...]. Standard library only, loopback only; every
loop is bounded in count and time."""

import http.client
import json
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import server_support  # noqa: E402

VAM = sys.argv[1]
TALLY = server_support.Tally()
check = TALLY.check
DEMO = {"start": [4.2, 0.25, 10.0], "goal": [7.65, 3.6, 10.0]}
# A 256-vertex polygon near the top of the workspace: every motion check tests it, so a
# plan of 200 000 iterations takes about 27 s.
POLYGON = {"obstacles": [{"polygon": [[2.5 + 0.4 * math.cos(2 * math.pi * k / 256),
                                       5.5 + 0.4 * math.sin(2 * math.pi * k / 256)] for k in range(256)]}]}


def start_server(*extra):
    """(process, port) of a server with `extra` flags."""
    proc, base = server_support.start_server(VAM, *extra)
    return proc, int(base.rsplit(":", 1)[1])


def stop(proc, within=20):
    proc.send_signal(signal.SIGTERM)
    t0 = time.time()
    try:
        code = proc.wait(timeout=within)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        code = "hung"
    return code, time.time() - t0


def status_of(proc, key):
    """A /proc/PID/status figure in MB (VmRSS, VmHWM)."""
    with open(f"/proc/{proc.pid}/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1]) / 1024.0
    return None


def call(port, method, path, body=None, headers=None, timeout=60):
    """(status, headers dict, parsed JSON or text) of one request on a new connection."""
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    h = {"Content-Type": "application/json"} if body is not None else {}
    h.update(headers or {})
    data = json.dumps(body).encode() if isinstance(body, (dict, list)) else body
    c.request(method, path, body=data, headers=h)
    r = c.getresponse()
    text = r.read().decode(errors="replace")
    c.close()
    try:
        doc = json.loads(text)
    except ValueError:
        doc = text
    return r.status, {k.lower(): v for k, v in r.getheaders()}, doc


def raw_exchange(port, head, chunks=(), timeout=10):
    """Sends `head` (bytes) then each chunk, stopping when the server closes; returns the
    (status, bytes sent, reply text) once the server has answered."""
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    sent = 0
    try:
        s.sendall(head)
        for chunk in chunks:
            try:
                s.sendall(chunk)
                sent += len(chunk)
            except OSError:
                break
        s.shutdown(socket.SHUT_WR)
    except OSError:
        pass
    reply = b""
    try:
        while True:
            part = s.recv(65536)
            if not part:
                break
            reply += part
    except OSError:
        pass
    s.close()
    text = reply.decode(errors="replace")
    status = int(text.split(" ", 2)[1]) if text.startswith("HTTP/1.1 ") else None
    return status, sent, text


def chunked(data, size):
    for i in range(0, len(data), size):
        part = data[i:i + size]
        yield b"%x\r\n" % len(part) + part + b"\r\n"
    yield b"0\r\n\r\n"


def test_chunked_body(port):
    """--max-body 1024 holds for a chunked body; a large one is refused while it streams."""
    body = b'{"poses": [[5, 2.9, 0]]}'
    head = (b"POST /api/indices HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nContent-Type: application/json\r\n"
            b"Transfer-Encoding: chunked\r\n\r\n" % port)
    status, _, text = raw_exchange(port, head, chunked(body + b" " * 500, 100))
    check(status == 200, f"a chunked body under the limit: {status} {text[:200]}")
    status, _, text = raw_exchange(port, head, chunked(body + b" " * 2000, 100))
    check(status == 413 and "--max-body" in text, f"a chunked body of 2 KB over --max-body 1024: {status} {text[:200]}")
    # 64 MB offered in 64 KB chunks: the server answers 413 and closes long before.
    before = status_of(SERVER, "VmHWM")
    block = b"%x\r\n" % 65536 + b" " * 65536 + b"\r\n"
    status, sent, text = raw_exchange(port, head, (block for _ in range(1024)))
    check(status == 413, f"a 64 MB chunked body: {status} {text[:200]}")
    check(sent < 32 << 20, f"the server stopped reading the chunked body: {sent} bytes were sent")
    grown = status_of(SERVER, "VmHWM") - before
    check(grown < 20, f"a 64 MB chunked body grew the server's peak by {grown:.1f} MB")
    # A Content-Length over the limit is refused before the body is read.
    status, _, text = raw_exchange(port, head.replace(b"Transfer-Encoding: chunked", b"Content-Length: 99999999"))
    check(status == 413, f"a Content-Length over the limit: {status} {text[:200]}")
    check(call(port, "GET", "/api/geometry")[0] == 200, "the server serves after the chunked bodies")


def test_host(port):
    """DNS rebinding: a Host that is not the server's is 403; its own names pass."""
    for host in ("evil.example:%d" % port, "evil.example", "127.0.0.1.evil.example:%d" % port, "localhostx"):
        status, _, doc = call(port, "GET", "/api/geometry", headers={"Host": host})
        check(status == 403 and "Host" in doc.get("error", ""), f"Host {host}: {status} {doc}")
        status, _, doc = call(port, "POST", "/api/indices", {"poses": [[5, 2.9, 0]]}, headers={"Host": host})
        check(status == 403, f"POST with Host {host}: {status}")
    for host in ("127.0.0.1:%d" % port, "localhost:%d" % port, "LOCALHOST", "[::1]:%d" % port, "localhost."):
        status, _, _ = call(port, "GET", "/api/geometry", headers={"Host": host})
        check(status == 200, f"Host {host}: {status}")
    status, _, text = raw_exchange(port, b"GET /api/geometry HTTP/1.0\r\n\r\n")
    check(status == 400 and "Host" in text, f"no Host header: {status} {text[:120]}")


def test_content_type(port):
    """A POST is JSON or 415: a page's "simple" cross-site POST (text/plain, a form) is refused."""
    body = json.dumps({"poses": [[5, 2.9, 0]]}).encode()
    for kind in ("text/plain", "text/plain;charset=UTF-8", "application/x-www-form-urlencoded",
                 "multipart/form-data; boundary=x", "application/jsonx"):
        status, _, doc = call(port, "POST", "/api/indices", body, headers={"Content-Type": kind})
        check(status == 415 and "application/json" in doc.get("error", ""), f"Content-Type {kind}: {status} {doc}")
    status, _, text = raw_exchange(port, b"POST /api/plan HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: %d\r\n\r\n%s"
                                   % (len(body), body))
    check(status == 415, f"a POST without Content-Type: {status}")
    for kind in ("application/json", "application/json; charset=utf-8", "Application/JSON"):
        status, _, _ = call(port, "POST", "/api/indices", body, headers={"Content-Type": kind})
        check(status == 200, f"Content-Type {kind}: {status}")


def test_methods(port):
    """OPTIONS and any other method an API path does not take: 405 with Allow."""
    for method, path, allow in (("OPTIONS", "/api/plan", "POST"), ("OPTIONS", "/api/indices", "POST"),
                                ("OPTIONS", "/api/map", "GET, HEAD, POST"), ("TRACE", "/api/geometry", "GET, HEAD"),
                                ("PUT", "/api/plan", "POST"), ("DELETE", "/api/scene", "GET, HEAD"),
                                ("PATCH", "/api/map", "GET, HEAD, POST"), ("POST", "/api/geometry", "GET, HEAD"),
                                ("GET", "/api/indices", "POST"), ("OPTIONS", "/", "GET, HEAD")):
        status, headers, doc = call(port, method, path, {} if method in ("PUT", "PATCH", "POST") else None)
        check(status == 405 and headers.get("allow") == allow and isinstance(doc, dict) and "error" in doc,
              f"{method} {path}: {status} Allow {headers.get('allow')!r} {doc}")
    status, headers, _ = call(port, "HEAD", "/api/geometry")
    check(status == 200, f"HEAD /api/geometry: {status}")
    status, _, doc = call(port, "OPTIONS", "/api/nothing")
    check(status == 404, f"OPTIONS on a path not served: {status}")
    status, _, text = raw_exchange(port, b"GET /api/geometry HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked"
                                   b"\r\n\r\n" + b"".join(chunked(b"x" * 5000, 1000)))
    check(status == 400 and "no body" in text, f"a GET with a chunked body: {status} {text[:120]}")


def test_trickle():
    """Clients sending a byte every 0.3 s do not hold the threads: with --threads 2 and two
    of them, GET / is answered once --request-timeout (1.5 s) cuts them, with 408."""
    proc, port = start_server("--threads", "2", "--request-timeout", "1.5")
    replies = []

    def trickle():
        s = socket.create_connection(("127.0.0.1", port), timeout=20)
        try:
            s.sendall(b"POST /api/indices HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                      b"Content-Length: 1000\r\n\r\n")
            t0 = time.time()
            while time.time() - t0 < 12:
                s.sendall(b" ")
                time.sleep(0.3)
        except OSError:
            pass
        try:
            replies.append(s.recv(4096).decode(errors="replace"))
        except OSError as e:
            replies.append(repr(e))
        s.close()

    threads = [threading.Thread(target=trickle) for _ in range(2)]
    try:
        for t in threads:
            t.start()
        time.sleep(0.5)
        t0 = time.time()
        try:
            status = call(port, "GET", "/", timeout=30)[0]
        except OSError as e:
            status = repr(e)
        waited = time.time() - t0
        check(status == 200 and waited < 6, f"GET / beside two trickling clients: {status} after {waited:.1f} s")
        for t in threads:
            t.join()
        check(len(replies) == 2 and all(r.startswith("HTTP/1.1 408") for r in replies),
              f"the trickling clients got 408: {[r[:40] for r in replies]}")
    finally:
        code, _ = stop(proc)
        check(code == 0, f"exit after the trickle test: {code}")


def test_plan_cap():
    """--max-plan-time 1 ends a plan of 200 000 iterations (27 s of work) at about 1 s."""
    proc, port = start_server("--max-plan-time", "1")
    try:
        t0 = time.time()
        status, _, doc = call(port, "POST", "/api/plan", dict(DEMO, iterations=200000, scene=POLYGON), timeout=120)
        took = time.time() - t0
        check(status == 200 and doc.get("planning_time_s", 99) < 1.5,
              f"a plan of 200 000 iterations under --max-plan-time 1: {status} planning {doc.get('planning_time_s')}")
        check(took < 8, f"it was answered in {took:.1f} s")
    finally:
        stop(proc)


def test_sigterm_mid_plan():
    """SIGTERM while a plan of "time": 1e6 (the option's bound; with --max-plan-time 1e300)
    runs and three wait: exit 0 within 3 s, every plan answered 503 or dropped, none run."""
    proc, port = start_server("--max-plan-time", "1e300", "--plan-wait", "1e6")
    answers, lock = [], threading.Lock()

    def plan(body):
        try:
            status, _, doc = call(port, "POST", "/api/plan", body, timeout=30)
            out = (status, doc)
        except OSError as e:
            out = (None, repr(e))
        with lock:
            answers.append(out)

    bodies = [dict(DEMO, time=1e6)] + [dict(DEMO, iterations=300, seed=k + 1) for k in range(3)]
    threads = []
    for body in bodies:
        threads.append(threading.Thread(target=plan, args=(body,)))
        threads[-1].start()
        time.sleep(0.2)
    time.sleep(1.0)
    code, took = stop(proc, within=30)
    check(code == 0 and took < 3, f"SIGTERM mid-plan: exit {code} after {took:.2f} s")
    for t in threads:
        t.join()
    check(len(answers) == 4 and all(s in (503, None) for s, _ in answers),
          f"no plan ran after the signal: {[(s, str(d)[:60]) for s, d in answers]}")


def test_plan_memory():
    """The resident size after 30 plans of the page's default (0.5 s here), each on a new
    connection: glibc's per-thread arenas kept 1.3 GB after 20 plans of 1 s."""
    proc, port = start_server()
    try:
        for k in range(30):
            status, _, doc = call(port, "POST", "/api/plan", dict(DEMO, time=0.5, seed=k + 1), timeout=60)
            if not check(status == 200, f"plan {k}: {status} {str(doc)[:100]}"):
                break
        rss, hwm = status_of(proc, "VmRSS"), status_of(proc, "VmHWM")
        print(f"after 30 plans: VmRSS {rss:.1f} MB, VmHWM {hwm:.1f} MB", flush=True)
        check(rss < 300, f"resident size after 30 plans: {rss:.1f} MB")
    finally:
        stop(proc)


def test_indices_memory():
    """Eight clients asking the largest indices request at once: the memory budget lets
    two run together, so the peak stays near two answers (about 40 MB each)."""
    proc, port = start_server("--max-body", "100000000")
    try:
        poses = [[3 + 0.0004 * i, 2 + 0.0003 * i, 10] for i in range(10000)]
        status, _, doc = call(port, "POST", "/api/indices", {"poses": poses + [[5, 2.9, 0]]})
        check(status == 400 and "10000" in doc.get("error", ""), f"one pose over the cap: {status} {str(doc)[:100]}")
        results = []

        def ask():
            try:
                results.append(call(port, "POST", "/api/indices", {"poses": poses}, timeout=120)[0])
            except OSError as e:
                results.append(repr(e))

        threads = [threading.Thread(target=ask) for _ in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        hwm = status_of(proc, "VmHWM")
        print(f"8 indices requests of 10 000 poses at once: VmHWM {hwm:.1f} MB", flush=True)
        check(results == [200] * 8, f"all answered: {results}")
        check(hwm < 200, f"peak resident size {hwm:.1f} MB")
    finally:
        stop(proc)
    # A budget that holds one answer and little more: the requests take turns (none
    # waits for memory while holding some, so none times out).
    proc, port = start_server("--request-memory", "60", "--plan-wait", "60")
    try:
        results = []
        threads = [threading.Thread(target=ask) for _ in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        hwm = status_of(proc, "VmHWM")
        print(f"the same with --request-memory 60: VmHWM {hwm:.1f} MB", flush=True)
        check(results == [200] * 8, f"all answered in turn: {results}")
        check(hwm < 130, f"peak resident size with --request-memory 60: {hwm:.1f} MB")
    finally:
        stop(proc)


def refused(*flags):
    """(exit status, stdout, stderr) of `vam serve` with flags it should refuse; "served"
    when it started serving instead (stopped after 10 s)."""
    proc = subprocess.Popen([VAM, "serve", "--port", "0", *flags], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        out, err = proc.communicate(timeout=10)
        return proc.returncode, out, err
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        return "served", out, err


def test_empty_host():
    code, out, err = refused("--host", "")
    check(code == 3 and "--host" in err and "http://:" not in out, f"--host '': {code} {out!r} {err!r}")
    for flags in (["--request-timeout", "0"], ["--request-timeout", "1e9"], ["--request-memory", "0"]):
        code, out, err = refused(*flags)
        check(code == 3 and flags[0] in err, f"serve {flags}: {code} {err!r}")


SERVER = None


def main():
    global SERVER
    only = sys.argv[2:]  # test names to run (all by default)
    SERVER, port = start_server("--max-body", "1024")
    try:
        for test in (test_chunked_body, test_host, test_content_type, test_methods):
            if only and test.__name__ not in only:
                continue
            test(port)
            check(SERVER.poll() is None, f"server alive after {test.__name__}")
    finally:
        code, _ = stop(SERVER)
        check(code == 0, f"exit status: {code}")
    for test in (test_empty_host, test_trickle, test_plan_cap, test_sigterm_mid_plan, test_plan_memory,
                 test_indices_memory):
        if only and test.__name__ not in only:
            continue
        t0 = time.time()
        test()
        print(f"{test.__name__}: {time.time() - t0:.1f} s", flush=True)
    return TALLY.summary()


if __name__ == "__main__":
    sys.exit(main())
