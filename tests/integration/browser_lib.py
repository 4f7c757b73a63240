"""Shared by the rating-page tests: a headless Chromium (Debian's chromium and chromedriver), a
polling wait that tolerates the page being mid-update, and a Session of browsers with numbered
screenshots and a failure that reports each page's state."""
import os
import sys
import time

from selenium import webdriver
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service


def chrome():
    """A headless Chromium with the browser console log kept (fail() prints it)."""
    o = Options()
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1300,900", "--no-first-run", "--no-default-browser-check",
              "--disable-background-networking", "--disable-extensions"]:
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def poll(pred, timeout):
    """pred()'s first truthy value within timeout seconds (an exception counts as not yet), or None."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        try:
            v = pred()
            if v:
                return v
        except Exception:
            pass
        time.sleep(0.05)
    return None


class Session:
    """The browsers of one test, its numbered screenshots and its failure: fail() saves a shot of
    every page, prints each browser's console log and exits 1; wait() fails on a time-out."""

    def __init__(self, shots_dir):
        self.shots = shots_dir
        self.step = 0
        self.drivers = []
        os.makedirs(shots_dir, exist_ok=True)

    def browser(self):
        d = chrome()
        self.drivers.append(d)
        return d

    def shot(self, d, name):
        self.step += 1
        d.save_screenshot(os.path.join(self.shots, "%02d-%s.png" % (self.step, name)))

    def fail(self, msg):
        for i, d in enumerate(self.drivers):
            try:
                self.shot(d, "failure" if len(self.drivers) == 1 else "failure-%d" % i)
            except Exception:
                pass
        print("FAIL:", msg, file=sys.stderr)
        for d in self.drivers:
            try:
                for entry in d.get_log("browser"):
                    print("browser console:", entry, file=sys.stderr)
            except Exception:
                pass
        sys.exit(1)

    def wait(self, pred, what, timeout=30.0):
        return poll(pred, timeout) or self.fail("timed out waiting for " + what)

    def quit(self):
        for d in self.drivers:
            d.quit()


def keys(d, *ks):
    """Types ks into whatever has the focus on d's page (as a person's keyboard does)."""
    ActionChains(d).send_keys(*ks).perform()


def rate_by_keyboard(session, d, value):
    """Rates the query on show by typing `value` and Enter, as a person does, confirming a
    "surprise" (a rating far from the model's prediction) with a second Enter; waits for the
    service's acceptance."""
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    ack = lambda: d.find_element(By.ID, "ack").get_attribute("data-verdict")
    d.find_element(By.TAG_NAME, "body").click()
    keys(d, *value, Keys.ENTER)
    v = session.wait(lambda: ack() in ("accepted", "surprise") and ack(), "the ack of " + value)
    if v == "surprise":
        keys(d, Keys.ENTER)
        session.wait(lambda: ack() == "accepted", "the ack of " + value)


def colour_pixels(d, rgb, tol=40, box=None, canvas="viewer"):
    """The opaque-ish pixels of d's canvas (by id) within tol of rgb in every channel; with box
    (x0, y0, x1, y1 in canvas pixels), of that part of the canvas only."""
    return d.execute_script("""
      const c = document.getElementById(arguments[0]), b = arguments[1] || [0, 0, c.width, c.height];
      const x0 = Math.max(0, Math.floor(b[0])), y0 = Math.max(0, Math.floor(b[1]));
      const w = Math.min(c.width, Math.ceil(b[2])) - x0, h = Math.min(c.height, Math.ceil(b[3])) - y0;
      if (w <= 0 || h <= 0) return 0;
      const d = c.getContext('2d').getImageData(x0, y0, w, h).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4)
        if (Math.abs(d[i] - %d) < %d && Math.abs(d[i + 1] - %d) < %d && Math.abs(d[i + 2] - %d) < %d && d[i + 3] > 200) ++n;
      return n;""" % (rgb[0], tol, rgb[1], tol, rgb[2], tol), canvas, list(box) if box else None)
