#!/usr/bin/python3
"""Claims: two experts, two pending queries (two experiments on one domain), a browser each.

Usage: web_claims_test.py URL_CAROL URL_DAN SHOTS_DIR
Carol's page opens first and shows the oldest query; Dan's page, opened next, shows the other one
(Carol's claim puts hers last in his queue, marked as hers). When Carol rates hers, Dan's page keeps
his. Then each rates what is shown until nothing is pending; every rating is accepted.
"""
import sys
import time

from selenium.webdriver.common.by import By

from browser_lib import Session
from selenium.webdriver.common.keys import Keys

URL_C, URL_D, SHOTS = sys.argv[1:4]
S = Session(SHOTS)
browser, shot, fail, wait = S.browser, S.shot, S.fail, S.wait


def shown(d):
    """(experiment, query id) of the query the page shows, or None."""
    el = d.find_element(By.ID, "current")
    q = el.get_attribute("data-query-id")
    if not q:
        return None
    return d.execute_script("return state.current && state.current.experiment_id"), q


def queue_text(d):
    return d.find_element(By.ID, "queue").text


def rate(d, who, value):
    q = shown(d)
    body = d.find_element(By.TAG_NAME, "body")
    for ch in str(value):
        body.send_keys(ch)
    body.send_keys(Keys.ENTER)
    v = wait(lambda: d.find_element(By.ID, "ack").get_attribute("data-verdict") in ("accepted", "surprise")
             and d.find_element(By.ID, "ack").get_attribute("data-verdict"), who + "'s ack of " + str(q))
    if v == "surprise":
        body.send_keys(Keys.ENTER)
        wait(lambda: d.find_element(By.ID, "ack").get_attribute("data-verdict") == "accepted",
             who + "'s ack of " + str(q))
    return q


try:
    carol = browser()
    carol.get(URL_C)
    # Both experiments have a query pending; Carol's page shows the oldest.
    wait(lambda: len(carol.find_elements(By.CSS_SELECTOR, "#queue li")) == 2, "two queries on Carol's page")
    c_first = wait(lambda: shown(carol), "a query on Carol's page")
    time.sleep(0.5)  # her claim reaches Dan's client
    dan = browser()
    dan.get(URL_D)
    wait(lambda: len(dan.find_elements(By.CSS_SELECTOR, "#queue li")) == 2, "two queries on Dan's page")
    d_first = wait(lambda: shown(dan), "a query on Dan's page")
    wait(lambda: "carol is looking at it" in queue_text(dan), "Carol's claim in Dan's queue")
    shot(carol, "carol-first")
    shot(dan, "dan-other-query")
    if d_first == c_first:
        fail("both experts were shown %s while another query waited" % (c_first,))
    if d_first[0] == c_first[0]:
        fail("Dan was shown a query of Carol's experiment: %s vs %s" % (d_first, c_first))
    # Carol rates hers; Dan's page keeps his query.
    rate(carol, "carol", 500)
    time.sleep(0.5)
    if shown(dan) != d_first:
        fail("Dan's query changed when Carol rated hers: %s -> %s" % (d_first, shown(dan)))
    # Then each rates what is shown until nothing is pending for a while.
    idle_since = None
    deadline = time.time() + 120
    while time.time() < deadline:
        busy = False
        for d, who in ((dan, "dan"), (carol, "carol")):
            if shown(d) and d.find_element(By.ID, "ack").get_attribute("data-verdict") != "sending":
                rate(d, who, 500)
                busy = True
        if busy:
            idle_since = None
        elif idle_since is None:
            idle_since = time.time()
        elif time.time() - idle_since > 3:
            break
        time.sleep(0.1)
    shot(carol, "carol-done")
    shot(dan, "dan-done")
    print("web_claims_test: carol first %s, dan first %s" % (c_first, d_first))
finally:
    S.quit()
