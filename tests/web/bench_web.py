#!/usr/bin/python3
"""kvp-web benchmarks (tests/bench/README.md, "web"), in Debian's headless Chromium.

1. Page load of a 2000-step plan: kvp_web_feeder --big 2000 publishes one request with a plan of
   2000 nodes, half its path executed; once kvp-web has rendered its SVG (svg_renders >= 1), the
   page is loaded --loads times, fresh each time, and timed from navigation start to the
   'kvp-plan-painted' mark (the SVG in the DOM, highlights applied, step log drawn, and the
   next frame laid out and painted).
2. Memory under churn: kvp_web_feeder --churn S runs requests for S seconds (4 started per
   second, 8 at once, 20..400 steps each, a status per step) while the page stays open on the
   newest request; kvp-web's RSS (/api/health) is sampled every 5 s.
Prints a table; exits 1 when the page shows less than the plan, its event stream is not live at
the end, or (with --max-ms) the median page load exceeds that.
"""
import argparse
import json
import statistics
import subprocess
import sys
import time
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service


def health(url):
    with urllib.request.urlopen(url + "api/health", timeout=30) as r:
        return json.load(r)


def until(pred, timeout, what):
    end = time.monotonic() + timeout
    while True:
        v = pred()
        if v:
            return v
        if time.monotonic() > end:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(0.05)


def start_web(build, domain, extra=()):
    p = subprocess.Popen([f"{build}/client/web/kvp-web", "--domain-id", str(domain), "--port", "0",
                          *extra], stdout=subprocess.PIPE, text=True)
    line = p.stdout.readline()
    return p, line.split()[1]


def browser():
    o = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1400,1000"):
        o.add_argument(a)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--feeder", required=True)
    ap.add_argument("--domain", type=int, default=46)
    ap.add_argument("--loads", type=int, default=10)
    ap.add_argument("--churn", type=float, default=600)
    ap.add_argument("--steps", type=int, default=2000)
    # A timing target fails only a run that asks for it (not ctest's smoke run, which a loaded
    # machine would fail for no fault of the code).
    ap.add_argument("--max-ms", type=float, default=0)
    # kvp-web's bounds for the memory run, e.g. --web-arg=--max-requests=200: small enough to
    # fill in the first minutes, so that the rest of the run shows whether RSS stays flat.
    ap.add_argument("--web-arg", action="append", default=[])
    ap.add_argument("--skip-load", action="store_true", help="the memory run only")
    ap.add_argument("--large", type=int, default=0,
                    help="also load a plan of this many steps and measure responsiveness")
    ap.add_argument("--table-every", type=float, default=50, help="s between rows of the RSS table")
    args = ap.parse_args()
    ok = True
    procs = []
    driver = None
    try:
        web, url = start_web(args.build, args.domain, args.web_arg)
        procs.append(web)
        driver = browser()
        if not args.skip_load:
            ok &= page_loads(args, url, driver, procs)
        if args.large:
            ok &= large_plan(args, url, driver, procs)
        if args.churn > 0:
            ok &= churn(args, url, driver, procs)
    finally:
        if driver:
            driver.quit()
        for p in procs:
            if p.poll() is None:
                p.terminate()
                p.wait()
    print("1 passed, 0 failed" if ok else "0 passed, 1 failed")
    return 0 if ok else 1


# Main-thread responsiveness of the page as it is: the long tasks (> 50 ms) it has had since
# navigation (PerformanceObserver, app.js), then 3 s of frames while the step log, the branch
# list and the plan box scroll a little each frame (their rAF intervals).
RESPONSIVENESS = """
const done = arguments[arguments.length - 1];
const boxes = ['#steplog', '#branches', '#svg-box', '#requests'].map((s) => document.querySelector(s));
const gaps = []; let last = performance.now(); const end = last + 3000; let dir = 1;
function frame(t) {
  gaps.push(t - last); last = t;
  for (const b of boxes) { if (!b) continue; b.scrollTop += 40 * dir; if (b.scrollTop + b.clientHeight >= b.scrollHeight) dir = -1; if (b.scrollTop <= 0) dir = 1; }
  if (t < end) requestAnimationFrame(frame);
  else done({ longTasks: window.kvpLongTasks || [], gaps: gaps.slice(1) });
}
requestAnimationFrame((t) => { last = t; requestAnimationFrame(frame); });
"""


def responsiveness(driver):
    r = driver.execute_async_script(RESPONSIVENESS)
    tasks = [d for _, d in r["longTasks"]]
    gaps = sorted(r["gaps"])
    p95 = gaps[int(0.95 * (len(gaps) - 1))] if gaps else 0
    return {"long_max": max(tasks, default=0), "long_n": len(tasks),
            "tbt": sum(max(0, d - 50) for d in tasks), "frame_p95": p95,
            "frame_max": gaps[-1] if gaps else 0, "frames": len(gaps)}


def fmt_resp(r):
    return (f"long tasks {r['long_n']} (max {r['long_max']:.0f} ms, blocking {r['tbt']:.0f} ms); "
            f"scrolling: {r['frames']} frames in 3 s, p95 {r['frame_p95']:.0f} ms, max "
            f"{r['frame_max']:.0f} ms")


def large_plan(args, url, driver, procs):
    """A plan of --large steps: the page must stay responsive (drawn or not)."""
    feeder = subprocess.Popen([args.feeder, "--domain", str(args.domain), "--big", str(args.large),
                               "--long", "1"], stdout=subprocess.PIPE, text=True)
    procs.append(feeder)
    assert "ready" in feeder.stdout.readline()
    print(feeder.stdout.readline().strip())
    until(lambda: health(url)["plans"] >= 1, 120, "the plan held")
    driver.get("about:blank")
    driver.get(url + "#bench-2000")
    ms = until(lambda: driver.execute_script(
        "const m = performance.getEntriesByName('kvp-plan-painted');"
        "return m.length ? m[0].startTime : null;"), 120, "the plan (or its fallback) shown")
    until(lambda: driver.execute_script("return document.querySelectorAll('#steplog .row').length"),
          60, "the step log drawn")
    r = responsiveness(driver)
    drawn = driver.execute_script("return document.querySelectorAll('#svg-box .kvp-node').length")
    fallback = driver.execute_script("const e = document.querySelector('#svg-box .too-large');"
                                     "return e ? e.textContent : ''")
    dom = driver.execute_script("return document.getElementsByTagName('*').length")
    print(f"large plan, {args.large} steps: shown in {ms:.0f} ms "
          f"({'fallback: ' + fallback[:60] if fallback else f'{drawn} SVG nodes drawn'}); "
          f"{dom} DOM elements; {fmt_resp(r)}")
    feeder.terminate()
    feeder.wait()
    return True


def page_loads(args, url, driver, procs):
    ok = True
    t0 = time.monotonic()
    feeder = subprocess.Popen([args.feeder, "--domain", str(args.domain), "--big", str(args.steps),
                               "--long", "1"],
                              stdout=subprocess.PIPE, text=True)
    procs.append(feeder)
    assert "ready" in feeder.stdout.readline()
    print(feeder.stdout.readline().strip())
    until(lambda: health(url)["svg_renders"] >= 1, 300, "the SVG rendering")
    render = time.monotonic() - t0
    times = []
    for _ in range(args.loads):
        driver.get("about:blank")
        driver.get(url + "#bench-2000")
        ms = until(lambda: driver.execute_script(
            "const m = performance.getEntriesByName('kvp-plan-painted');"
            "return m.length ? m[0].startTime : null;"), 60, "the plan shown")
        nodes = driver.execute_script("return document.querySelectorAll('#svg-box .kvp-node').length")
        lit = driver.execute_script("return document.querySelectorAll('#svg-box .kvp-executed').length")
        rows = driver.execute_script("return document.querySelectorAll('#steplog .row').length")
        times.append(ms)
        if ms > 3000:  # say where a slow load spent its time
            print("  slow load: " + driver.execute_script(
                "return performance.getEntriesByType('resource').map(r => r.name.split('/')"
                ".pop().slice(0, 24) + ' ' + Math.round(r.startTime) + '+' +"
                " Math.round(r.duration)).join(', ')"))
    resp = responsiveness(driver)
    svg_bytes = health(url)["svg_bytes"]
    med = statistics.median(times)
    print(f"page load, {args.steps}-step plan ({nodes} SVG nodes, {lit} highlighted, "
          f"{rows} step-log rows in the DOM), {args.loads} loads: median {med:.0f} ms, "
          f"max {max(times):.0f} ms; SVG {svg_bytes / 1e6:.2f} MB, first render "
          f"(plan published -> cached) {render:.1f} s")
    print("  loads (ms): " + " ".join(f"{t:.0f}" for t in times))
    print(f"  last load: {fmt_resp(resp)}")
    if nodes < args.steps - 5 or lit < 100:
        print(f"FAIL: the page showed {nodes} nodes, {lit} highlighted")
        ok = False
    if args.max_ms and med > args.max_ms:
        print(f"FAIL: median page load over {args.max_ms} ms")
        ok = False
    feeder.terminate()
    feeder.wait()
    return ok


def churn(args, url, driver, procs):
    ok = True
    feeder = subprocess.Popen([args.feeder, "--domain", str(args.domain), "--churn",
                               str(args.churn)], stdout=subprocess.PIPE, text=True)
    procs.append(feeder)
    assert "ready" in feeder.stdout.readline()
    driver.get(url)  # the page follows the newest live request
    samples = []
    end = time.monotonic() + args.churn
    while time.monotonic() < end and feeder.poll() is None:
        h = health(url)
        samples.append((time.monotonic(), h["rss_bytes"], h["requests"], h["plans"], h["svg_bytes"],
                        h.get("heap", {}).get("in_use_bytes", 0)))
        time.sleep(5)
    out = feeder.stdout.read().strip()
    feeder.wait()
    link = driver.find_element("id", "link").text
    first, last = samples[min(1, len(samples) - 1)], samples[-1]
    peak = max(s[1] for s in samples)
    print(f"churn {args.churn:.0f} s ({' '.join(args.web_arg) or 'default bounds'}): {out}; kvp-web "
          f"RSS {first[1] / 2**20:.1f} MiB at {first[0] - samples[0][0]:.0f} s, "
          f"{last[1] / 2**20:.1f} MiB at the end, peak {peak / 2**20:.1f} MiB; requests held "
          f"{last[2]}, plans held {last[3]}, SVG cache {last[4] / 2**20:.1f} MiB; page stream '{link}'")
    print("| t (s) | RSS (MiB) | heap in use (MiB) | requests | plans | SVG cache (MiB) |")
    print("|---|---|---|---|---|---|")
    next_row = 0.0
    for t, rss, req, plans, svg, heap in samples:
        if t - samples[0][0] + 2.5 < next_row and (t, rss) != samples[-1][:2]:
            continue
        next_row = t - samples[0][0] + args.table_every
        print(f"| {t - samples[0][0]:.0f} | {rss / 2**20:.1f} | {heap / 2**20:.1f} | {req} | "
              f"{plans} | {svg / 2**20:.1f} |")
    if link != "live":
        ok = False
    return ok



if __name__ == "__main__":
    sys.exit(main())
