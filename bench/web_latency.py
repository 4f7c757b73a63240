#!/usr/bin/python3
"""Rates every query of a running experiment through the page as fast as a browser can, then
prints the page's latency figures: query published (DDS source timestamp) -> in the page, and
submit -> RatingAck shown; and the page's weight and time to interactive.
Usage: web_latency.py URL SUMMARY_JSON N [POLICY_PID]: with POLICY_PID, stops at once (exit 1)
if that process ends without writing SUMMARY_JSON."""
import json
import os
import statistics
import sys
import time

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

URL, SUMMARY, N = sys.argv[1], sys.argv[2], int(sys.argv[3])
POLICY = int(sys.argv[4]) if len(sys.argv) > 4 else None


def policy_gone():
    if POLICY is None:
        return False
    try:
        os.kill(POLICY, 0)
        return False
    except ProcessLookupError:
        return not os.path.exists(SUMMARY)

opts = Options()
for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
          "--window-size=1300,900", "--no-first-run", "--disable-extensions"]:
    opts.add_argument(a)
d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
try:
    d.get(URL)
    nav = d.execute_script("""
        const n = performance.getEntriesByType('navigation')[0];
        const r = performance.getEntriesByType('resource').filter(e => !e.name.includes('/api/'));
        return {html: n.transferSize, resources: r.reduce((s, e) => s + e.transferSize, 0),
                interactive_ms: n.domInteractive, loaded_ms: n.loadEventEnd};""")
    rated = set()
    deadline = time.time() + 600
    while not os.path.exists(SUMMARY):
        if time.time() > deadline:
            sys.exit("no %s after 600 s" % SUMMARY)
        if policy_gone():
            sys.exit("arl-policy (pid %d) ended without writing %s" % (POLICY, SUMMARY))
        q = d.find_element(By.ID, "current").get_attribute("data-query-id")
        if q and q not in rated and d.find_element(By.ID, "ack").get_attribute("data-verdict") != "sending":
            ActionChains(d).send_keys("5", "0", "0", Keys.ENTER).perform()
            rated.add(q)
        time.sleep(0.005)
    time.sleep(0.5)
    b = d.execute_script("return window.arlBench")

    def pct(v, p):
        v = sorted(v)
        return v[min(len(v) - 1, int(round(p / 100.0 * (len(v) - 1))))]
    out = {"queries": len(b["visible"]), "acks": len(b["ack"])}
    for k in ("visible", "ack"):
        out[k + "_median_ms"] = round(statistics.median(b[k]), 1)
        out[k + "_p99_ms"] = round(pct(b[k], 99), 1)
    out.update({"page_bytes": nav["html"] + nav["resources"],
                "time_to_interactive_ms": round(nav["interactive_ms"], 1),
                "load_event_ms": round(nav["loaded_ms"], 1)})
    print(json.dumps(out))
    if out["queries"] < N:
        sys.exit("only %d queries seen, expected %d" % (out["queries"], N))
finally:
    d.quit()
