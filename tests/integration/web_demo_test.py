#!/usr/bin/python3
"""Demonstration on request through the page, played by headless Chromium.

Usage: web_demo_test.py URL SHOTS_DIR SUMMARY_JSON RESULT_JSON [--no-demo]
Against a running system (arl-policy with --demonstrations-per-minute 2): on the first query
`d` asks for a demonstration; the viewer plays the fresh trajectory, whose frames equal the
query's (the episode's original rollout) bit for bit; Esc returns to the query; a second `d` is
demonstrated too, a third within the minute is refused with the policy service's reason. Then
every query is rated 500 until SUMMARY_JSON exists. With --no-demo only the ratings are given
(the run to compare with). What it saw goes to RESULT_JSON; a screenshot per step to SHOTS_DIR.
"""
import json
import os
import sys
import time

from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

from browser_lib import Session, keys as send_keys

URL, SHOTS, SUMMARY, RESULT = sys.argv[1:5]
DEMO = "--no-demo" not in sys.argv[5:]
S = Session(SHOTS)
fail, wait = S.fail, S.wait


def shot(name):
    S.shot(driver, name)


def keys(*ks):
    send_keys(driver, *ks)


def attr(id_, name):
    return driver.find_element(By.ID, id_).get_attribute(name)


def text(id_):
    return driver.find_element(By.ID, id_).text


def current():
    return attr("current", "data-query-id")


def verdict():
    return attr("ack", "data-verdict")


def demo_state():
    return "hidden" not in attr("demo-banner", "class") and attr("demo-banner", "data-state")


def demonstrate(expect):
    """Presses d and waits for the banner to show `expect` (done or refused); returns its text."""
    before = driver.execute_script("return window.arlDemo ? window.arlDemo.request_id : null")
    keys("d")
    wait(lambda: demo_state() in ("requested", "queued", "done", "refused", "failed"), "the demo banner")
    if expect == "done":
        wait(lambda: demo_state() == "done" and
             driver.execute_script("return window.arlDemo && window.arlDemo.request_id") != before,
             "the demonstration to arrive (banner: %s)" % text("demo-banner"), 60)
    else:
        wait(lambda: demo_state() == expect, "a %s demonstration (banner: %s)" % (expect, text("demo-banner")), 60)
    return text("demo-banner")


driver = S.browser()
seen = {}
try:
    driver.get(URL)
    q1 = wait(lambda: current(), "the first query", 60)
    driver.find_element(By.TAG_NAME, "body").click()
    shot("first-query")
    if DEMO:
        # 1. `d`: the episode re-executed by the worker, played in the viewer.
        t0 = time.time()
        banner = demonstrate("done")
        ms = (time.time() - t0) * 1000
        shot("demonstration-playing")
        demo = driver.execute_script("return window.arlDemo")
        original = driver.execute_script(
            "return state.queries.find((q) => String(q.query_id) === arguments[0]).trajectory", q1)
        if demo["trajectory"] != original or demo["original"] != original:
            fail("the demonstration's frames differ from the episode's original rollout")
        if not demo["identical"] or "identical to the rollout shown" not in banner:
            fail("the page does not say the demonstration is identical: " + banner)
        if demo["trajectory"]["frame_count"] < 2 or not demo["trajectory"]["end_effector"]:
            fail("the demonstration has no frames: %r" % demo["trajectory"]["frame_count"])
        if not driver.execute_script("return arlViewer.shown().trajectory === window.arlDemo.trajectory"):
            fail("the viewer does not play the demonstration")
        if "re-executed on " not in banner or "round trip" not in banner:
            fail("the banner: " + banner)
        # It plays: the frame advances.
        f0 = text("frame")
        wait(lambda: text("frame") != f0, "the demonstration to play")
        seen["frames"] = demo["trajectory"]["frame_count"]
        seen["worker"] = demo["worker_id"]
        seen["first_ms"] = ms
        # 2. Esc: back to the query's own rollout.
        keys(Keys.ESCAPE)
        wait(lambda: driver.execute_script("return arlViewer.shown().trajectory !== window.arlDemo.trajectory"),
             "the viewer to return to the query")
        if "hidden" not in attr("demo-banner", "class"):
            fail("the demo banner stayed after Esc")
        shot("back-to-query")
        # 3. A second one is within the limit (2 a minute); a third is refused, with the reason.
        t0 = time.time()
        demonstrate("done")
        seen["second_ms"] = (time.time() - t0) * 1000
        keys(Keys.ESCAPE)
        banner = demonstrate("refused")
        if "at most 2 demonstrations per minute per expert" not in banner:
            fail("the refusal does not give the reason: " + banner)
        shot("refused-over-limit")
        seen["refused"] = banner
        if current() != q1:
            fail("the query shown changed during the demonstrations")

    # 4. Every query: 500, until the experiment ends.
    rated = set()
    deadline = time.time() + 240
    while not os.path.exists(SUMMARY):
        if time.time() > deadline:
            fail("the experiment did not finish")
        q = current()
        if q and q not in rated and verdict() != "sending":
            keys("5", "0", "0", Keys.ENTER)
            v = wait(lambda: verdict() == "surprise" and "surprise" or
                     verdict() == "accepted" and current() != q and "accepted" or
                     os.path.exists(SUMMARY) and "done", "the ack of query " + q)
            if v == "surprise":
                keys(Keys.ENTER)
                wait(lambda: verdict() == "accepted" and current() != q or os.path.exists(SUMMARY),
                     "the ack of query " + q)
            rated.add(q)
        time.sleep(0.05)
    shot("finished")
    seen["rated"] = len(rated)
    with open(RESULT, "w") as f:
        json.dump(seen, f)
    print("web_demo_test: %s; rated %d queries" % (json.dumps(seen) if DEMO else "no demonstrations", len(rated)))
finally:
    S.quit()
