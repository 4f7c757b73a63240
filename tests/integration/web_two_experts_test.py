#!/usr/bin/python3
"""Two experts, two pages on one query (headless Chromium, one browser each).

Usage: web_two_experts_test.py URL_ALICE URL_BOB SHOTS_DIR SUMMARY_JSON RESULT_JSON
Both pages show the pending query; Bob's page, reloaded mid-query, gets it back; Alice rates it;
Bob's page says that Alice rated it and moves on. Alice then rates the rest of the experiment.
"""
import json
import os
import sys
import time

from selenium.webdriver.common.by import By

from browser_lib import Session, keys
from selenium.webdriver.common.keys import Keys

URL_A, URL_B, SHOTS, SUMMARY, RESULT = sys.argv[1:6]
S = Session(SHOTS)
browser, shot, fail, wait = S.browser, S.shot, S.fail, S.wait


def attr(d, id_, name):
    return d.find_element(By.ID, id_).get_attribute(name)


def text(d, id_):
    return d.find_element(By.ID, id_).text


def current(d):
    return attr(d, "current", "data-query-id")


def rate(d, digits):
    """Types a rating and submits it, confirming a 'look again?' question."""
    q = current(d)
    keys(d, *digits, Keys.ENTER)
    v = wait(lambda: attr(d, "ack", "data-verdict") == "surprise" and "surprise" or
             attr(d, "ack", "data-verdict") == "accepted" and current(d) != q and "accepted" or
             os.path.exists(SUMMARY) and "done", "the ack of query " + q)
    if v == "surprise":
        keys(d, Keys.ENTER)
        wait(lambda: attr(d, "ack", "data-verdict") == "accepted" and current(d) != q or
             os.path.exists(SUMMARY), "the ack of query " + q)


alice, bob = browser(), browser()
try:
    alice.get(URL_A)
    bob.get(URL_B)
    q1 = wait(lambda: current(alice), "Alice's first query")
    wait(lambda: current(bob) == q1, "Bob's page to show the same query")
    # Bob reloads mid-query: the query comes back.
    bob.refresh()
    wait(lambda: current(bob) == q1 and bob.title.startswith("(1)"), "query %s after Bob's reload" % q1)
    shot(bob, "bob-after-reload")
    episode = int(text(alice, "current").split("episode ")[1].split(",")[0])
    alice.find_element(By.TAG_NAME, "body").click()
    rate(alice, "640")
    if "Accepted: 640" not in text(alice, "ack"):
        fail("Alice's ack: " + text(alice, "ack"))
    wait(lambda: attr(bob, "ack", "data-verdict") == "rated-elsewhere", "Bob's page to say who rated")
    if "Query %s was rated by alice" % q1 not in text(bob, "ack"):
        fail("Bob's page says: " + text(bob, "ack"))
    if current(bob) == q1:
        fail("Bob's page still shows the answered query")
    shot(bob, "bob-told-alice-rated")
    with open(RESULT, "w") as f:
        json.dump({"episode_id": episode, "rating": 640}, f)
    rated = {q1}
    deadline = time.time() + 240
    while not os.path.exists(SUMMARY):
        if time.time() > deadline:
            fail("the experiment did not finish")
        q = current(alice)
        if q and q not in rated and attr(alice, "ack", "data-verdict") != "sending":
            rate(alice, "510")
            rated.add(q)
        time.sleep(0.05)
    print("web_two_experts_test: Alice rated %d queries" % len(rated))
finally:
    S.quit()
