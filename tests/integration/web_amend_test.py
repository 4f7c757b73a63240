#!/usr/bin/python3
"""Amend and undo through the page, played by headless Chromium (selenium + chromedriver).

Usage: web_amend_test.py URL SHOTS_DIR SUMMARY_JSON RESULT_JSON
Against a running system (arl run --expert web): the first query is rated 700, then `a` opens
the amend mode on it with the bar at 700, 200 typed and Enter sends the amendment, which the
reward service acknowledges as version 2; the history shows "700 → 200 (amended)", also after a
reload. The second query is rated 500 and `u` takes it back (version 2, withdrawn). Every
further query is rated 500 until SUMMARY_JSON exists. The page shows the queries so far and
those left in the budget. What it did goes to RESULT_JSON; a screenshot per step to SHOTS_DIR.
"""
import json
import os
import sys
import time

from selenium.webdriver.common.by import By

from browser_lib import Session, keys as send_keys
from selenium.webdriver.common.keys import Keys

URL, SHOTS, SUMMARY, RESULT = sys.argv[1:5]
S = Session(SHOTS)
fail, wait = S.fail, S.wait


def shot(name):
    S.shot(driver, name)


def keys(*ks):
    send_keys(driver, *ks)


def text(id_):
    return driver.find_element(By.ID, id_).text


def attr(id_, name):
    return driver.find_element(By.ID, id_).get_attribute(name)


def current():
    return attr("current", "data-query-id")


def verdict():
    return attr("ack", "data-verdict")


def rate(value):
    """Types the value and submits it (again, if the page asks to look again)."""
    keys(*list(str(value)))
    wait(lambda: attr("bar", "aria-valuenow") == str(value), "the bar at %s" % value)
    keys(Keys.ENTER)
    v = wait(lambda: verdict() in ("surprise", "accepted") and verdict(), "the ack of %s" % value)
    if v == "surprise":
        keys(Keys.ENTER)
        wait(lambda: verdict() == "accepted", "the ack of %s" % value)


driver = S.browser()
try:
    driver.get(URL)
    q1 = wait(lambda: current(), "the first query")
    wait(lambda: "connected" in text("health"), "the link indicator")
    episode1 = int(text("current").split("episode ")[1].split(",")[0])
    driver.find_element(By.TAG_NAME, "body").click()

    # 1. Rate 700; the ack offers the keys to amend and undo.
    rate(700)
    if "Accepted: 700" not in text("ack") or "a amend, u undo" not in text("ack"):
        fail("the ack does not offer amend / undo: " + text("ack"))
    # The budget (4 queries) on the page, from ExperimentStatus.
    wait(lambda: "left of 4" in text("progress"), "the queries left in the budget: " + text("progress"))
    shot("rated-700")

    # 2. `a`: the amend mode on that rating, the bar at its value; 200 and Enter amend it.
    keys("a")
    wait(lambda: "hidden" not in attr("amend-banner", "class"), "the amend banner")
    banner = text("amend-banner")
    if "Amending your rating of query " + q1 not in banner or "now 700 (version 1)" not in banner:
        fail("the amend banner says: " + banner)
    if current() != q1 or attr("bar", "aria-valuenow") != "700":
        fail("amend mode shows query %s with the bar at %s" % (current(), attr("bar", "aria-valuenow")))
    shot("amend-mode")
    keys("2", "0", "0")
    wait(lambda: attr("bar", "aria-valuenow") == "200", "the bar at 200")
    keys(Keys.ENTER)
    wait(lambda: verdict() == "amended", "the ack of the amendment, got " + text("ack"))
    ack = text("ack")
    if "Amended: query " + q1 + " is now 200 (version 2)" not in ack or "round trip" not in ack:
        fail("the amendment's ack: " + ack)
    wait(lambda: "700 → 200" in text("history") and "(amended)" in text("history"),
         "the history to show the amendment: " + text("history"))
    if "hidden" not in attr("amend-banner", "class"):
        fail("the amend banner stayed")
    shot("amended-200")

    # 3. The next query: 500, then `u` takes it back.
    q2 = wait(lambda: current() not in ("", q1) and current(), "the second query")
    episode2 = int(text("current").split("episode ")[1].split(",")[0])
    rate(500)
    keys("u")
    wait(lambda: verdict() == "withdrawn", "the ack of the undo, got " + text("ack"))
    if "Undone: your rating of query " + q2 + " is withdrawn (version 2)" not in text("ack"):
        fail("the undo's ack: " + text("ack"))
    wait(lambda: "500 → withdrawn (undone)" in text("history"), "the history to show the undo")
    # The calibration anchors follow: the amended value, and no anchor for the withdrawn rating.
    anchors = [a.text for a in driver.find_elements(By.CSS_SELECTOR, "#anchors li")]
    if any("you rated 500" in a for a in anchors) or not any("you rated 200" in a for a in anchors):
        fail("the anchors after amend and undo are %r" % anchors)
    shot("undone")

    # 4. A reload keeps the history (the client's desk holds it, not the page).
    driver.refresh()
    wait(lambda: "700 → 200" in text("history") and "500 → withdrawn" in text("history"),
         "the history after a reload")
    shot("history-after-reload")
    with open(RESULT, "w") as f:
        json.dump({"amended_query": int(q1), "amended_episode": episode1,
                   "undone_query": int(q2), "undone_episode": episode2}, f)

    # 5. Every further query: 500.
    driver.find_element(By.TAG_NAME, "body").click()
    rated = {q1, q2}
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
    print("web_amend_test: rated %d queries, amended one, undid one" % len(rated))
finally:
    S.quit()
