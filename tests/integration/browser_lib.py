"""Shared by the rating-page tests: a headless Chromium (Debian's chromium and chromedriver) and a
polling wait that tolerates the page being mid-update."""
import time

from selenium import webdriver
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
