#!/usr/bin/python3
"""The real planning server's memory with kvp-web's page open (tests/bench/README.md, "web").

Runs a command that starts a kvp-server on --domain (e.g. the fleet benchmark,
tests/bench/fleet/kvp_fleet_bench --domain D), with kvp-web on the same domain and a headless
Chromium page open on it the whole time; samples the VmRSS of the kvp-server(s) of that domain
and of kvp-web every --every s and prints a table. A benchmark, not a test: no figure fails it,
only a page whose event stream is not live at the end.
"""
import argparse
import json
import os
import subprocess
import sys
import time
import urllib.request

sys.path.insert(0, os.path.dirname(__file__))
from bench_web import browser, start_web  # noqa: E402


def rss_of(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        return None
    return None


def servers(domain):
    """pids of kvp-server processes started with --domain-id <domain>."""
    out = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if argv and argv[0].endswith(b"kvp-server") and b"--domain-id" in argv:
            i = argv.index(b"--domain-id")
            if i + 1 < len(argv) and argv[i + 1] == str(domain).encode():
                out.append(int(pid))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--every", type=float, default=10)
    ap.add_argument("command", nargs=argparse.REMAINDER, help="-- the command that runs the server")
    args = ap.parse_args()
    cmd = args.command[1:] if args.command[:1] == ["--"] else args.command
    web, url = start_web(args.build, args.domain)
    driver = browser()
    driver.get(url)
    run = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    t0 = time.monotonic()
    rows = []
    try:
        while run.poll() is None:
            pids = servers(args.domain)
            srv = [rss_of(p) for p in pids]
            with urllib.request.urlopen(url + "api/health", timeout=30) as r:
                h = json.load(r)
            rows.append((time.monotonic() - t0, [x for x in srv if x], h["rss_bytes"], h["requests"]))
            time.sleep(args.every)
        out = run.stdout.read()
        link = driver.find_element("id", "link").text
    finally:
        driver.quit()
        web.terminate()
        web.wait()
    print(out.strip())
    print("| t (s) | kvp-server VmRSS (MiB) | kvp-web RSS (MiB) | requests held by kvp-web |")
    print("|---|---|---|---|")
    for t, srv, w, n in rows:
        s = ", ".join(f"{x / 2**20:.1f}" for x in srv) or "-"
        print(f"| {t:.0f} | {s} | {w / 2**20:.1f} | {n} |")
    print(f"page stream at the end: '{link}'")
    return 0 if link == "live" and run.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
