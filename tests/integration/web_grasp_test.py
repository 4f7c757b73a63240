#!/usr/bin/python3
"""The rating page draws the grasping task (issue 12, point 8), played by headless Chromium.

Usage: web_grasp_test.py URL SHOTS_DIR
Against a running grasp experiment over DDS (arl-reward, arl-policy, a worker, arl-expert web):
the first query is drawn as the hand seen from the side: every finger's links where the query's
joint angles put them (forward kinematics computed here, independently of the page, at the first,
a middle and the last frame), the palm at its scripted height, the object at the frame's centre;
the fingertip forces shown during the force window only; the outcome bars named by finger. Then
the query is rated with the keyboard and accepted. A screenshot per step goes to SHOTS_DIR.
"""
import math
import sys

from selenium.webdriver.common.by import By

import browser_lib
from browser_lib import Session, rate_by_keyboard

URL, SHOTS = sys.argv[1:3]
S = Session(SHOTS)
driver = S.browser()
fail, wait = S.fail, S.wait


def shot(name):
    S.shot(driver, name)


def js(code):
    return driver.execute_script(code)


FINGERS = ("finger 1", "finger 2", "thumb")


def palm(q):
    """The palm's centre (y, z) per frame: the scene's moving object named so."""
    return next(o["centres"] for o in q["scene"]["objects"] if o["label"] == "palm")


def kinematics(q, frame, f):
    """Finger f's four joint points (y, z) at `frame`: from the palm's underside, each link turned
    by the sum of the angles so far, curling toward y = 0 (the hand's constants from the scene's
    parameters, the points computed here, independently of the task's scene code)."""
    g = q["scene"]["parameters"]
    finger_y = g["finger_y"][f]
    y, z = palm(q)[frame]
    y += finger_y
    z -= g["palm_size"][1] / 2
    toward = -1.0 if finger_y > 0 else 1.0
    pts, a = [(y, z)], 0.0
    for link in range(3):
        a += q["trajectory"]["joint_angles"][9 * frame + 3 * f + link]
        y += toward * g["link_length"][link] * math.sin(a)
        z -= g["link_length"][link] * math.cos(a)
        pts.append((y, z))
    return pts


def colour_pixels(rgb, tol=40):
    return browser_lib.colour_pixels(driver, rgb, tol)


try:
    driver.get(URL)
    wait(lambda: driver.find_element(By.ID, "current").get_attribute("data-query-id"), "the first query")
    q = js("return arlViewer.shown()")
    if q["scene"]["kind"] != "grasp":
        fail("the scene is %r, not the grasping task" % q["scene"])
    n = q["trajectory"]["frame_count"]
    if q["trajectory"]["joint_count"] != 9 or n < 3 or len(palm(q)) != n:
        fail("a grasp query with %d joints, %d frames, %d palm positions"
             % (q["trajectory"]["joint_count"], n, len(palm(q))))
    legend = driver.find_element(By.ID, "legend").text
    for word in ("thumb", "finger 2 (behind finger 1)", "box", "fingertip force"):
        if word not in legend:
            fail("the legend %r lacks %r" % (legend, word))
    outcome = driver.find_element(By.ID, "outcome").text
    for name in ("finger 1 force (N)", "finger 2 force (N)", "thumb force (N)", "rotation (10°)"):
        if name not in outcome:
            fail("the outcome bars %r are not named %r" % (outcome, name))
    # The palm starts at rest and is lifted by the end (the wrist's script: 10 cm).
    z_start, z_end = palm(q)[0][1], palm(q)[-1][1]
    lift_height = q["scene"]["parameters"]["lift_height"][0]
    if abs((z_end - z_start) - lift_height) > 1e-6:
        fail("the palm rises %.4f m, the script %.4f m" % (z_end - z_start, lift_height))

    red = {}
    for frame, name in ((0, "first-frame"), (n // 3, "lifting"), (n - 1, "last-frame")):
        js("arlViewer.seek(%d)" % frame)
        d = wait(lambda: (js("return arlViewer.drawn()") or {}).get("frame") == frame and
                 js("return arlViewer.drawn()"), "the hand drawn at frame %d" % frame)
        for f in range(3):
            want = kinematics(q, frame, f)
            got = d["chains"][FINGERS[f]]
            err = max(math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in zip(want, got))
            if err > 1e-9:
                fail("frame %d, finger %d drawn at %r, its joint angles put it at %r" % (frame, f, got, want))
            if not all(p[1] < want[0][1] for p in want[1:]):
                fail("frame %d, finger %d reaches above the palm: %r" % (frame, f, want))
        ee = q["trajectory"]["end_effector"]
        drawn_object = next(c for name, c in d["objects"].items() if name.startswith("box"))
        drawn_palm = d["objects"]["palm"]
        if drawn_object != [ee[2 * frame], ee[2 * frame + 1]] or drawn_palm != palm(q)[frame]:
            fail("frame %d: object %r / palm %r, not the frame's" % (frame, drawn_object, drawn_palm))
        if colour_pixels((0x82, 0x50, 0xdf)) < 30:
            fail("frame %d: no thumb drawn (purple pixels)" % frame)
        if colour_pixels((0x9a, 0x67, 0x00), 50) < 20:
            fail("frame %d: no object outline drawn" % frame)
        red[frame] = colour_pixels((0xcf, 0x22, 0x2e))
        shot(name)
    # The fingertip forces are the outcome's window: faint before it, drawn in it.
    if not red[n - 1] > 2 * red[0] + 20:
        fail("the fingertip forces are not shown in the force window (red pixels %r)" % red)

    # The query is rated like any other.
    rate_by_keyboard(S, driver, "500")
    shot("accepted")
    print("web_grasp_test: query %s drawn at frames 0, %d, %d (red force pixels %r) and rated"
          % (q["query_id"], n // 3, n - 1, red))
finally:
    S.quit()
