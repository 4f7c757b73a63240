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
