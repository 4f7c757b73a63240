#!/usr/bin/python3
"""The rating page draws the throwing task from its generic scene alone, played by headless Chromium.

Usage: web_throw_test.py URL SHOTS_DIR
Against a running throw experiment over DDS (arl-reward, arl-policy, a worker, arl-expert web):
the first query is named "throwing a ball", its legend names the basket and its outcome bar
"landing x (m)"; at the first, a middle and the last frame the arm is drawn where the query's
joint angles put it (forward kinematics computed here from the scene's constants, independently
of the task's scene code and of the page) and the ball where the query's end effector is; the
ball's flight is drawn (more ball-coloured pixels at the end than at the start); the basket ring
stands on the drawn ground at its distance. Then the query is rated with the keyboard and
accepted. A screenshot per step goes to SHOTS_DIR.
"""
import math
import sys

from selenium.webdriver.common.by import By

from browser_lib import Session, colour_pixels, rate_by_keyboard

URL, SHOTS = sys.argv[1:3]
S = Session(SHOTS)
driver = S.browser()
fail, wait = S.fail, S.wait
BALL, ARM, MARKER, GROUND = (0x1f, 0x6f, 0xeb), (0x3b, 0x44, 0x50), (0xcf, 0x22, 0x2e), (0x9a, 0xa4, 0xae)
BASKET_DISTANCE = 2.0  # m: the task's default (configs/throw_pi.txtpb sets none)


def js(code):
    return driver.execute_script(code)


def pixels(rgb, tol=40, box=None):
    return colour_pixels(driver, rgb, tol, box)


def kinematics(q, frame):
    """The arm's joint points (x, y) at `frame`: from the shoulder at (0, base_height), link k
    turned by the sum of the angles up to k (x_{k+1} = x_k + l_k cos a, y likewise with sin)."""
    g = q["scene"]["parameters"]
    lengths, links = g["link_length"], q["trajectory"]["joint_count"]
    x, y, a = 0.0, g["base_height"][0], 0.0
    pts = [(x, y)]
    for k in range(links):
        a += q["trajectory"]["joint_angles"][links * frame + k]
        x += lengths[k] * math.cos(a)
        y += lengths[k] * math.sin(a)
        pts.append((x, y))
    return pts


def ball(q, frame):
    ee = q["trajectory"]["end_effector"]
    return (ee[2 * frame], ee[2 * frame + 1])


def far(a, b):
    return max(math.hypot(p[0] - r[0], p[1] - r[1]) for p, r in zip(a, b))


try:
    driver.get(URL)
    wait(lambda: driver.find_element(By.ID, "current").get_attribute("data-query-id"), "the first query")
    q = js("return arlViewer.shown()")
    sc, tr = q["scene"], q["trajectory"]
    if sc.get("kind") != "throwing" or sc.get("title") != "throwing a ball":
        fail("the scene is %r / %r, not the throwing task" % (sc.get("kind"), sc.get("title")))
    n = tr["frame_count"]
    if tr["joint_count"] != 2 or n < 3 or len(tr["end_effector"]) != 2 * n:
        fail("a throw query with %d joints, %d frames, %d end-effector values"
             % (tr["joint_count"], n, len(tr["end_effector"])))
    # The task's defaults: two links of 0.5 m, the shoulder 1 m above the ground.
    g = sc["parameters"]
    if g.get("link_length") != [0.5, 0.5] or g.get("base_height") != [1.0]:
        fail("the scene's arm constants %r are not the task's defaults" % g)
    shown = driver.find_element(By.ID, "waiting").text
    if "throwing a ball" not in shown:
        fail("the page does not name the task: %r" % shown)
    legend = driver.find_element(By.ID, "legend").text
    for word in ("arm", "ball", "basket", "landing"):
        if word not in legend:
            fail("the legend %r lacks %r" % (legend, word))
    outcome = driver.find_element(By.ID, "outcome").text
    if "landing x (m)" not in outcome:
        fail("the outcome bar is not named 'landing x (m)': %r" % outcome)

    W, H = js("return [document.getElementById('viewer').width, document.getElementById('viewer').height]")
    blue, d = {}, None
    for frame, name in ((0, "first-frame"), (n // 2, "middle-frame"), (n - 1, "last-frame")):
        js("arlViewer.seek(%d)" % frame)
        d = wait(lambda: (js("return arlViewer.drawn()") or {}).get("frame") == frame and
                 js("return arlViewer.drawn()"), "the throw drawn at frame %d" % frame)
        want, got = kinematics(q, frame), d["chains"].get("arm")
        if not got or len(got) != 3 or far(want, got) > 1e-9:
            fail("frame %d: the arm drawn at %r, its joint angles put it at %r" % (frame, got, want))
        if far([ball(q, frame)], [d["tracks"].get("ball", (math.inf, math.inf))]) > 1e-12:
            fail("frame %d: the ball drawn at %r, the query's end effector is at %r"
                 % (frame, d["tracks"].get("ball"), ball(q, frame)))
        if frame == 0 and far([ball(q, 0)], [want[-1]]) > 1e-6:
            fail("the ball %r is not in the hand %r at the start" % (ball(q, 0), want[-1]))
        if pixels(ARM) < 100:
            fail("frame %d: no arm drawn (%d arm-coloured pixels)" % (frame, pixels(ARM)))
        blue[frame] = pixels(BALL)
        S.shot(driver, name)
    # The flight is drawn: the trail behind the ball at the end, the ball alone at the start.
    if not blue[n - 1] > 2 * blue[0] + 100:
        fail("the ball's flight is not drawn (ball-coloured pixels %r)" % blue)
    # The ball is released and comes down: it ends off the hand, at the ground, where the landing
    # marker is.
    x_end, y_end = ball(q, n - 1)
    if far([ball(q, n - 1)], [kinematics(q, n - 1)[-1]]) < 0.05 or not (0.0 <= y_end < 0.1):
        fail("the ball ends at %r, not on the ground away from the hand" % ((x_end, y_end),))
    landing = d["markers"].get("landing")
    if not landing or far([landing["at"]], [(x_end, 0.0)]) > 1e-9:
        fail("the landing marker %r is not under the ball's end %r" % (landing, x_end))

    # The basket: a ring at its distance on the ground, drawn on the canvas where the ground is.
    basket, ground = d["markers"].get("basket"), d["paths"].get("ground")
    if not basket or not ground:
        fail("no basket %r or ground %r drawn" % (basket, ground))
    if far([basket["at"]], [(BASKET_DISTANCE, 0.0)]) > 1e-12:
        fail("the basket is at %r, not %g m away on the ground" % (basket["at"], BASKET_DISTANCE))
    (gx0, gy0), (gx1, gy1) = ground["points"][0], ground["points"][-1]
    (px0, py0), (px1, py1) = ground["canvas"][0], ground["canvas"][-1]
    bx, by = basket["canvas"]
    if gy0 != 0.0 or gy1 != 0.0 or abs(py0 - py1) > 1e-9 or abs(by - py0) > 1e-9:
        fail("the basket (canvas y %.2f) is not on the ground (canvas y %.2f..%.2f)" % (by, py0, py1))
    want_bx = px0 + (BASKET_DISTANCE - gx0) / (gx1 - gx0) * (px1 - px0)
    if abs(bx - want_bx) > 1e-6 or not (10 <= bx <= W - 10 and 10 <= by <= H - 10):
        fail("the basket at canvas x %.2f, on the ground at %.2f (canvas %dx%d)" % (bx, want_bx, W, H))
    # Independently of the hook: the ring's pixels around that point, the ground's along its line.
    r = basket["radius"]
    hits = sum(pixels(MARKER, 50, (bx + r * math.cos(a) - 2.5, by + r * math.sin(a) - 2.5,
                                   bx + r * math.cos(a) + 2.5, by + r * math.sin(a) + 2.5)) > 0
               for a in (2 * math.pi * k / 24 for k in range(24)))
    if r < 8 or hits < 20:
        fail("the basket ring (radius %.1f px) is drawn at %d of 24 points around (%.1f, %.1f)" % (r, hits, bx, by))
    on_ground = pixels(GROUND, 30, (min(px0, px1), py0 - 2, max(px0, px1), py0 + 2))
    if on_ground < 0.3 * abs(px1 - px0):
        fail("the ground is not drawn along canvas y %.1f (%d pixels)" % (py0, on_ground))

    # The query is rated like any other.
    rate_by_keyboard(S, driver, "500")
    S.shot(driver, "accepted")
    print("web_throw_test: query %s drawn at frames 0, %d, %d (ball pixels %r; landing x %.3f m; basket at "
          "canvas (%.1f, %.1f), ring %.1f px, %d/24) and rated" % (q["query_id"], n // 2, n - 1, blue, x_end, bx, by,
                                                                  r, hits))
finally:
    S.quit()
