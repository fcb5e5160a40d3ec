#!/usr/bin/python3
"""kvp-web in a real headless Chromium during a real FORCE SENSING run over loopback DDS.

Starts kvp-server, kvp-sim, the arm and force agents of lwr1 and kvp-web on their own DDS
domain, runs `kvp execute`, and checks through the page (Debian's chromium + chromium-driver,
driven by python3-selenium): the page lists the request, the current step changes as the
agents work, the branch taken after each `lift` is the one the simulator's truth
(deploy/scenarios/force_sensing.yaml) dictates, in the branch list and as the taken edge of the
plan SVG, and the final state is SUCCEEDED; then a second request canceled with `kvp cancel`
shows CANCELED in the page within 1 s of `kvp cancel` returning (it returns once the server
reports CANCELED); then a third request naming no robot, whose revision the server republishes
once it has dispatched lwr1, ends up drawn with lwr1 on every action node and the page holding
the revision's current content hash, and SUCCEEDS. Every wait is on a condition with a generous time-out, never a fixed sleep.

Usage: browser_test.py --build BUILD_DIR --deploy DEPLOY_DIR [--domain N] [--speed S]
Prints "N passed, N failed" and exits non-zero on a failure.
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

from selenium import webdriver
from selenium.common.exceptions import WebDriverException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By


class Proc:
    """A child process whose stdout is collected by a thread, killed at the end."""

    def __init__(self, argv, log):
        self.log = open(log, "w")
        self.p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=self.log, text=True)
        self.lines = []
        self.cv = threading.Condition()
        threading.Thread(target=self._drain, daemon=True).start()

    def _drain(self):
        for line in self.p.stdout:
            with self.cv:
                self.lines.append(line)
                self.cv.notify_all()

    def wait_for(self, pattern, timeout):
        end = time.monotonic() + timeout
        with self.cv:
            while True:
                for line in self.lines:
                    m = re.search(pattern, line)
                    if m:
                        return m
                left = end - time.monotonic()
                if left <= 0 or self.p.poll() is not None:
                    return None
                self.cv.wait(min(left, 0.5))

    def stop(self):
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGTERM)
            try:
                self.p.wait(10)
            except subprocess.TimeoutExpired:
                self.p.kill()
                self.p.wait()


def until(pred, timeout, what, poll=0.02):
    end = time.monotonic() + timeout
    while True:
        try:
            v = pred()
        except WebDriverException:
            v = None
        if v:
            return v
        if time.monotonic() > end:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(poll)


def click_until_shown(driver, row_selector, shown, timeout, what):
    """Clicks the row until `shown()`: the page's windowed lists redraw their rows, so a row
    found a moment ago may be gone (stale) when clicked; it is looked up again each time."""
    def attempt():
        driver.find_element(By.CSS_SELECTOR, row_selector).click()
        return shown()
    until(attempt, timeout, what, poll=0.1)


def truth(scenario):
    """container -> spillable, from the simulator's scenario (its hidden facts)."""
    out = {}
    text = open(scenario).read()
    for m in re.finditer(r'\{id: (c\d+),[^}]*\n?[^}]*hidden: \{spillable: "(true|false)"', text):
        out[m.group(1)] = m.group(2) == "true"
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--deploy", required=True)
    ap.add_argument("--domain", type=int, default=45)
    ap.add_argument("--speed", type=float, default=3.0)
    args = ap.parse_args()
    b, d, dom = args.build, args.deploy, str(args.domain)
    scenario = f"{d}/scenarios/force_sensing.yaml"
    problem = f"{d}/domains/problems/force-03.kvp"
    kvp = [f"{b}/client/kvp", "--domain-id", dom, "--timeout", "60"]
    expected = truth(scenario)
    assert len(expected) == 3, f"could not read the truth from {scenario}: {expected}"
    logs = tempfile.mkdtemp(prefix="kvp-web-browser-")
    procs, results = [], []
    driver = None

    def check(name, fn):
        try:
            fn()
            results.append((name, None))
            print(f"[ PASS ] {name}", flush=True)
        except Exception as e:  # noqa: BLE001: report every failure and go on
            results.append((name, e))
            print(f"[ FAIL ] {name}: {e}", flush=True)

    try:
        server = Proc([f"{b}/server/kvp-server", "--config", f"{d}/server.yaml", "--domain-id", dom],
                      f"{logs}/server.log")
        procs.append(server)
        sim_argv = [f"{b}/drivers/kvp-sim", "--domain-id", dom, "--scenario", scenario,
                    "--speed", str(args.speed)]
        sim = Proc(sim_argv, f"{logs}/sim.log")
        procs.append(sim)
        for role in ("arm", "force"):
            procs.append(Proc([f"{b}/drivers/kvp-agent", "--domain-id", dom, "--scenario", scenario,
                               "--robot", "lwr1", "--role", role, "--speed", str(args.speed)],
                              f"{logs}/agent-{role}.log"))
        web = Proc([f"{b}/client/web/kvp-web", "--domain-id", dom, "--port", "0"], f"{logs}/web.log")
        procs.append(web)
        m = web.wait_for(r"kvp-web: (http://127\.0\.0\.1:\d+/)", 60)
        assert m, "kvp-web printed no URL"
        url = m.group(1)
        assert server.wait_for("up", 60), "kvp-server did not come up"

        opts = webdriver.ChromeOptions()
        for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--window-size=1400,1000"):
            opts.add_argument(a)
        driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
        driver.set_page_load_timeout(60)
        driver.get(url)
        until(lambda: driver.find_element(By.ID, "link").text == "live", 60, "the event stream")

        run = Proc(kvp + ["execute", "-d", "force_sensing", "-p", problem, "-r", "lwr1",
                          "--request-id", "web-1"], f"{logs}/execute-1.log")
        procs.append(run)
        text = lambda i: driver.find_element(By.ID, i).text  # noqa: E731

        def select_request(rid):
            click_until_shown(driver, f'#requests .row[data-id="{rid}"]',
                              lambda: text("detail-id") == rid, 120, f"{rid} listed and selected")

        def lists_request():
            until(lambda: driver.find_elements(By.CSS_SELECTOR, '#requests .row[data-id="web-1"]'),
                  90, "web-1 in the request list")
            until(lambda: text("detail-id") == "web-1", 30, "web-1 selected")
        check("the page lists the request", lists_request)

        seen = []

        def current_step_changes():
            def two_steps():
                s = text("current-step")
                cur = driver.find_elements(By.CSS_SELECTOR, "#svg-box .kvp-node.kvp-current")
                if s != "none" and cur and (not seen or seen[-1] != s):
                    seen.append(s)
                return len(seen) >= 2
            until(two_steps, 120, "the current step to change (seen: %s)" % seen)
        check("the current step changes as the agents work", current_step_changes)

        def succeeds():
            until(lambda: text("detail-state") == "SUCCEEDED", 180, "SUCCEEDED")
        check("the final state shows SUCCEEDED", succeeds)

        def branches_are_the_truth():
            until(lambda: len(driver.find_elements(By.CSS_SELECTOR, "#branches .row")) == 3, 30,
                  "three branches")
            got = {}
            for li in driver.find_elements(By.CSS_SELECTOR, "#branches .row"):
                c = re.search(r"\((c\d+)\)", li.get_attribute("data-sensed")).group(1)
                got[c] = li.get_attribute("data-outcome") == "true"
                # In the SVG: the taken edge out of this branch node leads to the transfer the
                # truth asks for (upright for a spillable container).
                rev, step = re.match(r"r(\d+):(\d+)", li.get_attribute("data-ref")).groups()
                taken = driver.find_elements(
                    By.CSS_SELECTOR, f'#svg-box g.kvp-edge.kvp-taken[id^="r{rev}-e{step}-"]')
                assert len(taken) == 1, f"{c}: {len(taken)} taken edges out of r{rev}:{step}"
                to = taken[0].get_attribute("id").split("-")[2]
                label = driver.find_element(By.ID, f"r{rev}-s{to}").text
                # "r1:5  transferUpright c1 source target\nlwr1/arm": the step, then the action.
                assert label.startswith(f"r{rev}:{to} "), f"{c}: node label {label!r}"
                action = label.split(None, 1)[1]
                want = "transferUpright" if expected[c] else "transferFast"
                assert action.startswith(want) and c in action, f"{c}: took {label!r}, not {want}"
            assert got == expected, f"page shows {got}, truth {expected}"
        check("the branch taken after each lift is the simulator's truth", branches_are_the_truth)

        def cancel_within_1s():
            # The first run left every container on the target: a fresh simulator puts the
            # world back as the scenario starts, so that the second request has work to do.
            sim.stop()
            procs.append(Proc(sim_argv, f"{logs}/sim-2.log"))
            run2 = Proc(kvp + ["execute", "-d", "force_sensing", "-p", problem, "-r", "lwr1",
                               "--request-id", "web-2"], f"{logs}/execute-2.log")
            procs.append(run2)
            select_request("web-2")
            until(lambda: text("detail-id") == "web-2" and text("current-step") != "none", 90,
                  f"web-2 executing a step (shows {text('detail-state')})")
            c = subprocess.run(kvp + ["cancel", "web-2"], capture_output=True, text=True,
                               timeout=120)
            returned = time.monotonic()
            assert c.returncode == 0, f"kvp cancel: exit {c.returncode}: {c.stdout}{c.stderr}"
            until(lambda: text("detail-state") == "CANCELED", 10, "CANCELED", poll=0.01)
            latency = time.monotonic() - returned
            print(f"   CANCELED in the page {latency * 1000:.0f} ms after kvp cancel returned")
            assert latency <= 1.0, f"CANCELED shown {latency:.2f} s after kvp cancel returned"
        check("a kvp cancel shows CANCELED within 1 s", cancel_within_1s)

        def dispatched_plan_is_redrawn():
            # No robot named: the server plans, dispatches lwr1 and republishes the revision
            # with the robot filled in (same revision number). The picture must end up with
            # lwr1 on every action node and the revision's current hash. (In the runs so far
            # the page's first fetch came after the republish, so this passes with the
            # re-rendering disabled too; the unit tests WebHttp.ARevisionRepublished... and
            # PrefetchRendersARepublishedRevision are the ones that fail on stale keying.)
            sim.stop()
            procs.append(Proc(sim_argv, f"{logs}/sim-3.log"))
            run3 = Proc(kvp + ["execute", "-d", "force_sensing", "-p", problem,
                               "--request-id", "web-3"], f"{logs}/execute-3.log")
            procs.append(run3)
            select_request("web-3")

            def redrawn():
                got = driver.execute_script(
                    "const box = document.querySelector('#svg-box');"
                    "const labels = [...box.querySelectorAll('.kvp-node.kvp-action')].map(n => n.textContent);"
                    "return [box.dataset.hash || '', labels];")
                hash_, labels = got
                if not labels or not all("lwr1/" in lab for lab in labels):
                    return False
                d = json.load(urllib.request.urlopen(url + "api/request?id=web-3", timeout=30))
                want = [r["hash"] for r in d["revisions"] if r["revision"] == d["revision"]]
                return want and hash_ == want[0]
            until(redrawn, 120, "web-3's picture with lwr1 on every action and the current hash")
            until(lambda: text("detail-state") == "SUCCEEDED", 180, "web-3 SUCCEEDED")
        check("a request naming no robot is drawn with the robot dispatch chose",
              dispatched_plan_is_redrawn)
    except Exception as e:  # noqa: BLE001
        results.append(("setup", e))
        print(f"[ FAIL ] setup: {e}", flush=True)
    finally:
        if driver is not None:
            try:
                driver.save_screenshot(f"{logs}/page.png")
            except WebDriverException:
                pass
            driver.quit()
        for p in reversed(procs):
            p.stop()
    failed = [n for n, e in results if e is not None]
    if failed:
        print(f"logs and the last screenshot in {logs}")
    print(f"{len(results) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
