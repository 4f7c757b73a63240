#!/usr/bin/python3
"""A person rating through the page, played by headless Chromium (selenium + chromedriver).

Usage: web_expert_test.py URL SHOTS_DIR SUMMARY_JSON RESULT_JSON
Against a running system (arl-reward, arl-policy, a worker, arl-expert web): the pending query
appears with the count in the title; the keyboard sets the bar; an out-of-range value is refused
with the reason shown; Enter submits and the ack is shown in words with its round trip; every
further query is rated until the experiment writes SUMMARY_JSON. What it typed goes to
RESULT_JSON for the shell side to find in the reward service's record. A screenshot per step
goes to SHOTS_DIR.
"""
import json
import os
import sys
import time

from selenium.webdriver.common.by import By

from browser_lib import Session, keys as send_keys, poll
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


driver = S.browser()
try:
    driver.get(URL)
    # 1. The pending query appears, and the title counts it.
    q1 = wait(lambda: current(), "the first query to appear")
    wait(lambda: driver.title.startswith("(1)"), "the title to count 1 query, got " + driver.title)
    wait(lambda: "connected" in text("health"), "the link indicator to say connected")
    # The progress panel is current while the first query is shown: its iteration's 20 rollouts
    # are done and it is the first of the 4 queries of the budget (not "0 queries", as when the
    # count came only with the iteration's RewardReply).
    progress_1 = "iteration 0 · rollouts 20/60 · 1 query so far, 3 left of 4"
    poll(lambda: progress_1 in text("progress"), 10) or \
        fail("the progress panel says %r while query 1 is shown, not %r" % (text("progress"), progress_1))
    if current() != q1:
        fail("query 1 went away before it was rated")
    time.sleep(0.4)  # let the animation draw a few frames
    # Blind: the model's prediction is not shown before the rating.
    if "hidden" not in attr("prediction", "class"):
        fail("the prediction is visible before rating: " + text("prediction"))
    shot("pending-query")
    body = driver.find_element(By.TAG_NAME, "body")
    body.click()

    # 2. Out of range (the scale is 0..1000): refused, with the reason in words.
    keys("1", "5", "0", "0")
    wait(lambda: attr("value", "value") == "1500", "the field to show 1500")
    if "outside the scale" not in text("value-note"):
        fail("no warning while typing 1500: " + text("value-note"))
    keys(Keys.ENTER)
    wait(lambda: attr("ack", "data-verdict") == "refused", "the refusal of 1500")
    if "outside the scale [0, 1000]" not in text("ack"):
        fail("the refusal does not say why: " + text("ack"))
    if current() != q1:
        fail("the query went away after a refused rating")
    shot("out-of-range-refused")

    # 3. The keyboard sets the bar: digits replace, arrows step on the fine grid (5), PgUp on
    # the coarse one (50).
    for _ in range(4):
        keys(Keys.BACKSPACE)
    keys("7", "5", "0")
    wait(lambda: attr("bar", "aria-valuenow") == "750", "the bar at 750")
    keys(Keys.ARROW_UP)
    wait(lambda: attr("bar", "aria-valuenow") == "755", "ArrowUp to 755")
    keys(Keys.PAGE_UP)
    wait(lambda: attr("bar", "aria-valuenow") == "800", "PageUp to 800")
    keys(Keys.ARROW_DOWN)
    wait(lambda: attr("bar", "aria-valuenow") == "795", "ArrowDown to 795")
    if attr("value", "value") != "795":
        fail("the number field shows " + attr("value", "value") + ", the bar 795")
    # The bar's fill matches: 79.5 % of its height.
    fill = driver.execute_script(
        "return document.getElementById('bar-fill').getBoundingClientRect().height /"
        " document.getElementById('bar').getBoundingClientRect().height")
    if abs(fill - 0.795) > 0.01:
        fail("the bar is filled to %.3f, not 0.795" % fill)
    shot("bar-set-795")

    # 4. Enter: 795 is a surprise for the first query (prior 0 +- 100): the prediction is revealed
    # and the expert is asked to look again; a second Enter submits it as it is.
    episode = int(driver.find_element(By.ID, "current").text.split("episode ")[1].split(",")[0])
    keys(Keys.ENTER)
    wait(lambda: attr("ack", "data-verdict") == "surprise", "the look-again question")
    if "Look again? 795 is 8.0 σ from the model's prediction 0 ± 100" not in text("ack"):
        fail("the surprise is not explained: " + text("ack"))
    if "Model: 0 ± 100" not in text("prediction"):
        fail("the prediction is not revealed: " + text("prediction"))
    shot("surprise-look-again")
    # Enter submits; the ack comes back in words with its round trip.
    keys(Keys.ENTER)
    wait(lambda: attr("ack", "data-verdict") == "accepted", "the ack of 795")
    ack = text("ack")
    if "Accepted: 795" not in ack or "round trip" not in ack or "the model predicted 0 ± 100" not in ack:
        fail("the ack does not say what was kept: " + ack)
    if "795" not in text("history"):
        fail("the history does not list the rating")
    shot("accepted")
    # 5. The next query: "can't judge" (c), told in words that it is not asked again.
    q2 = wait(lambda: current() != q1 and current(), "the second query")
    # The learner's progress, from ExperimentStatus (the run is 60 rollouts long), counts the
    # second query (a warm-start one, in the same iteration) as soon as it is shown.
    progress_2 = "iteration 0 · rollouts 20/60 · 2 queries so far, 2 left of 4"
    poll(lambda: progress_2 in text("progress"), 10) or \
        fail("the progress panel says %r while query 2 is shown, not %r" % (text("progress"), progress_2))
    episode2 = int(driver.find_element(By.ID, "current").text.split("episode ")[1].split(",")[0])
    if "hidden" not in attr("prediction", "class"):
        fail("the prediction of a new query is visible before rating")
    # Calibration: the rollout rated 795 is offered as an anchor, viewable in the viewer.
    anchors = driver.find_elements(By.CSS_SELECTOR, "#anchors li")
    if len(anchors) != 1 or "you rated 795" not in anchors[0].text:
        fail("the anchors are %r" % [a.text for a in anchors])
    anchors[0].click()
    wait(lambda: "Viewing query 1" in text("anchor-banner") and "which you rated 795" in text("anchor-banner"),
         "the anchor in the viewer")
    shot("calibration-anchor")
    driver.find_element(By.TAG_NAME, "body").click()
    keys(Keys.ESCAPE)
    wait(lambda: "hidden" in attr("anchor-banner", "class"), "back from the anchor")
    keys("c")
    wait(lambda: attr("ack", "data-verdict") == "cant-judge", "the ack of can't judge")
    if "will not be asked again" not in text("ack") or "can't judge" not in text("history"):
        fail("can't judge not acknowledged in words: " + text("ack"))
    shot("cant-judge")
    with open(RESULT, "w") as f:
        json.dump({"query_id": int(q1), "episode_id": episode, "rating": 795,
                   "cant_judge_episode": episode2}, f)

    # 6. The emergency stop, pressed with the mouse on the header's button while the run goes on
    #    (no robot here: the page says so; hw_bridge.sh checks that a bridge obeys the request).
    driver.find_element(By.ID, "estop").click()
    wait(lambda: attr("ack", "data-verdict") == "estop" and "sent" in text("ack"), "the stop's ack")
    if "EMERGENCY STOP sent: heard by" not in text("ack"):
        fail("the emergency stop was not confirmed: " + text("ack"))
    shot("emergency-stop")

    # 7. Every further query until the experiment is over: 500 each, typed.
    rated = {q1, q2}
    deadline = time.time() + 240
    while not os.path.exists(SUMMARY):
        if time.time() > deadline:
            fail("the experiment did not finish")
        q = current()
        if q and q not in rated and attr("ack", "data-verdict") != "sending":
            keys("5", "0", "0", Keys.ENTER)
            v = wait(lambda: attr("ack", "data-verdict") == "surprise" and "surprise" or
                     attr("ack", "data-verdict") == "accepted" and current() != q and "accepted" or
                     os.path.exists(SUMMARY) and "done", "the ack of query " + q)
            if v == "surprise":
                keys(Keys.ENTER)  # submit it as it is
                wait(lambda: attr("ack", "data-verdict") == "accepted" and current() != q or
                     os.path.exists(SUMMARY), "the ack of query " + q)
            rated.add(q)
            if len(rated) == 3:
                shot("third-query-accepted")
        time.sleep(0.05)
    wait(lambda: current() == "", "the page to show nothing pending")

    wait(lambda: driver.title == "ARL rating", "the title without a count")
    # Whether the learner still asked at the end, in the panel's words (web_expert.sh checks
    # them against the record): the finished status carries the model's last word.
    poll(lambda: "finished" in text("progress") and "stopped asking" in text("progress"), 10)
    with open(RESULT) as f:
        result = json.load(f)
    result["final_progress"] = text("progress")
    with open(RESULT, "w") as f:
        json.dump(result, f)
    shot("finished")
    print("web_expert_test: rated %d queries" % len(rated))
finally:
    S.quit()
