"""The HMI in a real browser: Debian's chromium, headless, driven by
chromium-driver through python3-selenium, against `ovicut sim --hmi` with a
SCAN_FAILED injected in the first scan. The page shows the cell Stopped;
Start without login is refused; after login Reset and Start run a carcass
through its phases; the alarm appears, is acknowledged, the operator Unholds
and the carcass completes. A screenshot goes to the build folder.
Usage: hmi_browser_test.py OVICUT_BINARY SOURCE_DIR SCREENSHOT.png"""
import sys
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

from hmi_rig import Cell


def check(cond, what):
    if not cond:
        raise AssertionError(what)
    print("ok  ", what)


def browser():
    o = webdriver.ChromeOptions()
    o.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,800",
              "--no-first-run", "--disable-extensions", "--disable-background-networking"):
        o.add_argument(a)
    return webdriver.Chrome(service=Service(executable_path="/usr/bin/chromedriver"), options=o)


def run(cell, d, shot):
    d.set_page_load_timeout(15)
    # The panel's screen: a 1280x800 viewport, whatever the window decorations.
    d.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                      {"width": 1280, "height": 800, "deviceScaleFactor": 1, "mobile": False})
    d.get(cell.url())
    wait = WebDriverWait(d, 30, poll_frequency=0.05)
    text = lambda i: d.find_element(By.ID, i).text
    button = lambda c: d.find_element(By.CSS_SELECTOR, f'button[data-cmd="{c}"]')
    wait.until(lambda _: text("state") == "Stopped")
    check(True, "the page shows the cell Stopped")
    # Every phase and state the page shows, recorded in the page (polling
    # over WebDriver on a loaded machine would miss short ones).
    d.execute_script("""
      window.seen = {phase: [], state: []};
      for (const id of ['phase', 'state'])
        new MutationObserver(() => window.seen[id].push(document.getElementById(id).textContent))
          .observe(document.getElementById(id), {childList: true, characterData: true, subtree: true});""")
    check(not button("Reset").is_enabled() and not button("Start").is_enabled(), "buttons greyed out without login")
    d.execute_script("command('Start')")
    wait.until(lambda _: "refused" in text("message"))
    check("log in" in text("message"), "Start without login refused: " + text("message"))
    check(cell.status()["state"] == "Stopped", "and the cell did not move")

    d.find_element(By.ID, "token").send_keys(cell.token)
    d.find_element(By.ID, "login").click()
    wait.until(lambda _: button("Reset").is_enabled())
    check(not button("Start").is_enabled(), "logged in: Reset allowed, Start greyed out while Stopped")
    button("Reset").click()
    wait.until(lambda _: text("state") == "Idle")
    wait.until(lambda _: button("Start").is_enabled())
    button("Start").click()
    check(True, "Start with login works")
    phases = set()
    long_wait = WebDriverWait(d, 60, poll_frequency=0.05)

    def alarm_shown(_):
        phases.add(text("phase"))
        return d.find_elements(By.CSS_SELECTOR, '#alarms li[data-code="SCAN_FAILED"]')

    long_wait.until(alarm_shown)
    check(True, f"the SCAN_FAILED alarm appears (phases seen: {sorted(phases)})")
    wait.until(lambda _: text("state") == "Held")
    li = d.find_element(By.CSS_SELECTOR, '#alarms li[data-code="SCAN_FAILED"]')
    check("scan" in li.text.lower(), "with its operator text and time: " + li.text.replace("\n", " | "))
    li.find_element(By.CSS_SELECTOR, "button.ack").click()
    acked = '#alarms li.acked[data-code="SCAN_FAILED"]'
    wait.until(lambda _: d.find_elements(By.CSS_SELECTOR, acked))
    check("acknowledged (hmi 127.0.0.1:" in text("alarms"), "acknowledged, by whom")
    d.save_screenshot(shot)  # an alarm on the board: the most telling picture
    wait.until(lambda _: button("Unhold").is_enabled())
    button("Unhold").click()

    def completed(_):
        phases.add(text("phase"))
        return text("completed") == "1"

    long_wait.until(completed)
    phases |= set(d.execute_script("return window.seen.phase"))
    states = []
    for x in d.execute_script("return window.seen.state"):
        if not states or states[-1] != x:
            states.append(x)
    check(len(phases - {"—"}) >= 5, f"the carcass went through its phases: {sorted(phases)}")
    check({"Idle", "Execute", "Held"} <= set(states), f"and the page through the states: {states}")
    check(text("alarms") == "none", "the alarm cleared by Unhold")
    time.sleep(0.5)
    d.find_element(By.ID, "plan").get_attribute("src")
    journal = cell.journal()
    check("Acknowledge SCAN_FAILED from hmi 127.0.0.1:" in journal, "the acknowledgement is journaled")
    check("Unhold from hmi 127.0.0.1:" in journal, "and the Unhold")

    # The calibration buttons: a rollback with no previous calibration is
    # accepted, checked and refused by the cell, which says why on the board;
    # then a calibration is asked for the next Start.
    wait.until(lambda _: button("CalibrationRollback").is_enabled())
    check(button("Calibrate").is_enabled(), "nothing runs: Calibrate and Roll back enabled")
    button("CalibrationRollback").click()
    wait.until(lambda _: "CalibrationRollback" in text("message"))
    check("checking calib.json.previous" in text("message"), "Roll back: " + text("message"))
    long_wait.until(lambda _: d.find_elements(By.CSS_SELECTOR, '#alarms li[data-code="CALIBRATION_INVALID"]'))
    check(True, "no previous calibration: CALIBRATION_INVALID on the board")
    wait.until(lambda _: button("Calibrate").is_enabled())
    button("Calibrate").click()
    wait.until(lambda _: text("message").startswith("Calibrate:"))
    check("next Start runs the calibration" in text("message"), "Calibrate: " + text("message"))
    journal = cell.journal_with(["CalibrationRollback from hmi 127.0.0.1:", "Calibrate from hmi 127.0.0.1:",
                                 "rollback refused"])
    check("CalibrationRollback from hmi 127.0.0.1:" in journal and "Calibrate from hmi 127.0.0.1:" in journal,
          "both journaled with source hmi")
    check("rollback refused" in journal, "and the refused rollback with it")


def main():
    cell = Cell(sys.argv[1], sys.argv[2], carcasses=1, fault="scan_failed@scan_move")
    d = None
    try:
        d = browser()
        run(cell, d, sys.argv[3])
        d.save_screenshot(sys.argv[3].replace(".png", "-done.png"))
    except Exception:
        if d is not None:
            d.save_screenshot(sys.argv[3].replace(".png", "-failed.png"))
        print(open(cell.dir + "/sim.log").read()[-3000:])
        raise
    finally:
        if d is not None:
            d.quit()
        cell.stop()


if __name__ == "__main__":
    main()
