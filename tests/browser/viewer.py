"""The viewer in a real browser: headless Chromium driven through chromedriver.

Run by .ci/run after the release build:

    python tests/browser/viewer.py --cli target/release/skfacl [--screenshots DIR]

It writes pages with `skfacl simulate` and `skfacl view` into a temporary folder,
opens them and checks, for each: no console error; the positions the page shows
at a set of instants equal the trajectory file's, bit for bit; the slider and the
play button change them; the canvas is not blank. A 10^6-step trajectory's page
opens and plays; a 200-step episode's page is under 1 MB (asserted) and its
opening time is measured and printed (a target, not asserted).
"""

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"


def run(cli, *args):
    subprocess.run([cli, *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def read_rows(path, keep=None):
    """The trajectory CSV's rows as floats (only the rows in `keep`, if given)."""
    rows = {}
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        for k, row in enumerate(reader):
            if keep is None or k in keep:
                rows[k] = [float(v) for v in row]
    return header, rows


def browser(profile):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--user-data-dir=" + profile,
        "--window-size=1500,950",
    ]:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def open_page(driver, path):
    """Opens `path`; returns the seconds until the viewer was ready."""
    start = time.perf_counter()
    driver.get("file://" + os.path.abspath(path))
    deadline = time.time() + 120
    while not driver.execute_script("return !!(window.skfaclViewer && window.skfaclViewer.ready)"):
        if time.time() > deadline:
            raise AssertionError(f"{path}: the viewer never got ready")
        time.sleep(0.01)
    return time.perf_counter() - start


def console_errors(driver):
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def state(driver, player=0):
    return driver.execute_script("return window.skfaclViewer.state(arguments[0])", player)


def seek(driver, position, player=0):
    return driver.execute_script(
        "return window.skfaclViewer.seek(arguments[0], arguments[1])", position, player
    )


def check_positions(shown, row, pursuers, what):
    """The positions of one episode's state equal the CSV row's, exactly."""
    expected = {"t": row[0], "evader": (row[1], row[2], row[3])}
    assert shown["time"] == expected["t"], (what, shown["time"], expected["t"])
    e = shown["evader"]
    assert (e["x"], e["y"], e["heading"]) == expected["evader"], (what, e, expected)
    for i in range(pursuers):
        p = shown["pursuers"][i]
        want = (row[4 + 3 * i], row[5 + 3 * i], row[6 + 3 * i])
        assert (p["x"], p["y"], p["heading"]) == want, (what, i, p, want)


def distinct_canvas_colours(driver, index=0):
    return driver.execute_script(
        """
        var c = document.querySelectorAll('canvas.view')[arguments[0]];
        var d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        var seen = new Set();
        for (var i = 0; i < d.length; i += 4) { seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]); }
        return seen.size;
        """,
        index,
    )


def check_episode_page(driver, page, csvs, screenshot=None):
    """Values at a set of instants, the slider, the play button, the canvas."""
    seconds = open_page(driver, page)
    errors = console_errors(driver)
    assert not errors, errors
    tables = [read_rows(c) for c in csvs]
    pursuers = (len(tables[0][0]) - 4) // 3
    n = len(tables[0][1])
    s = state(driver)
    check_positions(s["episodes"][0], tables[0][1][0], pursuers, "first instant")
    for k in sorted({1, n // 3, n // 2, n - 2, n - 1}):
        s = seek(driver, k)
        assert s["position"] == k
        for j, (_, rows) in enumerate(tables):
            shown = s["episodes"][j]
            check_positions(shown, rows[int(shown["step"])], pursuers, f"{page} episode {j} instant {k}")
        # The side panel shows the same instant.
        panel = driver.find_element(By.CSS_SELECTOR, ".panel [data-agent='evader']").text
        assert f"{s['episodes'][0]['evader']['x']:.3f}" in panel, panel
    # The slider: keyboard steps move the shown instant.
    seek(driver, 0)
    slider = driver.find_element(By.CSS_SELECTOR, "input.time")
    slider.send_keys(Keys.ARROW_RIGHT)
    slider.send_keys(Keys.ARROW_RIGHT)
    s = state(driver)
    assert s["position"] == 2, s["position"]
    check_positions(s["episodes"][0], tables[0][1][2], pursuers, "slider")
    slider.send_keys(Keys.END)
    assert state(driver)["position"] == n - 1
    # Play from the start: time goes on, then pause holds it.
    seek(driver, 0)
    driver.find_element(By.CSS_SELECTOR, "button.play").click()
    time.sleep(0.6)
    driver.find_element(By.CSS_SELECTOR, "button.play").click()
    s = state(driver)
    assert s["position"] > 0 and not s["playing"], s["position"]
    check_positions(s["episodes"][0], tables[0][1][s["position"]], pursuers, "played")
    held = s["position"]
    time.sleep(0.3)
    assert state(driver)["position"] == held
    seek(driver, n * 2 // 3)
    colours = distinct_canvas_colours(driver)
    assert colours > 20, f"the canvas looks blank: {colours} colours"
    if screenshot:
        driver.save_screenshot(screenshot)
    errors = console_errors(driver)
    assert not errors, errors
    return seconds, colours


def open_folder(driver, cli, sweep, folder):
    """Runs ``skfacl SWEEP --quick`` into ``folder``, views it as ``folder.html`` and
    opens that page (no console errors); returns the seconds it took to open."""
    run(cli, sweep, "--quick", "--quiet", "--out", folder)
    run(cli, "view", folder, "--out", folder + ".html")
    seconds = open_page(driver, folder + ".html")
    assert not console_errors(driver)
    return seconds


def long_csv(cli, folder, steps):
    """A Case 2 trajectory of `steps` steps: the horizon moved out, no capture."""
    template = os.path.join(folder, "long.toml")
    run(cli, "scenario", "--preset", "case2", "--out", template)
    text = open(template).read()
    lines = [
        f"horizon = {steps}.0" if line.startswith("horizon =") else line for line in text.splitlines()
    ]
    open(template, "w").write("\n".join(lines) + "\n")
    path = os.path.join(folder, "long.csv")
    run(cli, "simulate", "--scenario", template, "--method", "kc", "--trajectory", path)
    return path


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", required=True)
    parser.add_argument("--screenshots", help="save the pages' screenshots (PNG) here")
    parser.add_argument("--long-steps", type=int, default=1_000_000)
    args = parser.parse_args()
    cli = os.path.abspath(args.cli)
    folder = tempfile.mkdtemp(prefix="skfacl-viewer-")
    shots = os.path.abspath(args.screenshots) if args.screenshots else None
    if shots:
        os.makedirs(shots, exist_ok=True)
    profile = os.path.join(folder, "profile")
    os.mkdir(profile)
    driver = browser(profile)
    try:
        f = lambda name: os.path.join(folder, name)
        shot = lambda name: os.path.join(shots, name) if shots else None
        # Knowledge control and SK-FACL (trained briefly) from the same Case 2 start.
        run(cli, "train", "--preset", "case2", "--method", "sk-facl", "--episodes", "2000",
            "--save", f("policy.json"), "--quiet")
        run(cli, "simulate", "--preset", "case2", "--method", "kc",
            "--trajectory", f("kc.csv"), "--episode", f("kc.json"))
        run(cli, "simulate", "--preset", "case2", "--policy", f("policy.json"),
            "--trajectory", f("sk.csv"), "--episode", f("sk.json"), "--html", f("sk.html"))
        # Case 2's episode: 200 steps (its horizon, no capture distance).
        size = os.path.getsize(f("sk.html"))
        _, rows = read_rows(f("sk.csv"))
        print(f"episode page: {len(rows) - 1} steps, {size} bytes")
        assert size < 1_000_000, size
        seconds, colours = check_episode_page(driver, f("sk.html"), [f("sk.csv")], shot("viewer_episode.png"))
        print(f"episode page opened in {seconds * 1000:.0f} ms (target < 1000 ms); canvas {colours} colours")
        # The per-step values in the page: guide heading plus correction is the heading.
        s = seek(driver, 10)
        p = s["episodes"][0]["pursuers"][0]
        assert p["guide"] is not None and p["correction"] is not None and p["reward"] is not None, p
        episode = json.load(open(f("sk.json")))
        assert p["guide"] == episode["pursuers"][0]["guide_heading"][9], p
        assert p["correction"] == episode["pursuers"][0]["correction"][9], p
        # Two episodes on one canvas.
        run(cli, "view", f("kc.json"), f("sk.json"), "--out", f("both.html"))
        seconds, _ = check_episode_page(driver, f("both.html"), [f("kc.csv"), f("sk.csv")], shot("viewer_two_episodes.png"))
        print(f"two-episode page opened in {seconds * 1000:.0f} ms")
        # A long trajectory: thinned for drawing, exact values at the embedded instants.
        start = time.perf_counter()
        long_path = long_csv(cli, folder, args.long_steps)
        run(cli, "view", long_path, "--out", f("long.html"))
        print(f"{args.long_steps}-step trajectory and its page written in {time.perf_counter() - start:.1f} s; "
              f"CSV {os.path.getsize(long_path) / 1e6:.0f} MB, page {os.path.getsize(f('long.html')) / 1e6:.1f} MB")
        seconds = open_page(driver, f("long.html"))
        assert not console_errors(driver)
        kept = driver.execute_script("return window.skfaclViewer.players[0].primary.kept")
        positions = [0, 1, kept // 2, kept - 1]
        steps = {}
        for k in positions:
            steps[k] = int(seek(driver, k)["episodes"][0]["step"])
        header, rows = read_rows(long_path, set(steps.values()))
        assert steps[kept - 1] == args.long_steps, steps
        for k in positions:
            check_positions(seek(driver, k)["episodes"][0], rows[steps[k]], 2, f"long instant {k}")
        t0 = time.perf_counter()
        seek(driver, kept // 3)
        redraw = time.perf_counter() - t0
        driver.find_element(By.CSS_SELECTOR, "button.play").click()
        time.sleep(0.5)
        driver.find_element(By.CSS_SELECTOR, "button.play").click()
        assert state(driver)["position"] > kept // 3
        assert distinct_canvas_colours(driver) > 20
        assert not console_errors(driver)
        print(f"long page: {kept} embedded instants, opened in {seconds:.2f} s, one seek and redraw {redraw * 1000:.0f} ms")
        # A results folder: its index, and a run played in place.
        seconds = open_folder(driver, cli, "reproduce", f("results"))
        runs = driver.find_elements(By.CSS_SELECTOR, ".run")
        assert runs, "no run listed"
        name = runs[0].get_attribute("data-run")
        runs[0].find_element(By.CSS_SELECTOR, "button.open").click()
        _, rows = read_rows(os.path.join(f("results"), "trajectories", name + ".csv"))
        s = seek(driver, 5)
        check_positions(s["episodes"][0], rows[5], 2, "results run")
        images = driver.execute_script(
            "return Array.from(document.images).filter(function (i) { return i.complete && i.naturalWidth > 0; }).length")
        tables = len(driver.find_elements(By.CSS_SELECTOR, ".doc table"))
        assert tables > 0, "no summary table"
        if shots:
            driver.save_screenshot(shot("viewer_results.png"))
        assert not console_errors(driver)
        print(f"results page: {len(runs)} runs, {tables} tables, {images} figures loaded, opened in {seconds:.2f} s")
        # The two-sided study's folder: its reports, figures and payoff curves.
        seconds = open_folder(driver, cli, "two-sided", f("two-sided"))
        curves = driver.execute_script(
            "return document.querySelectorAll('canvas.curve').length + ':' + "
            "document.querySelectorAll('select.curve-choice option').length")
        assert not curves.startswith("0:") and not curves.endswith(":0"), curves
        print(f"two-sided page: curves shown:choices {curves}, opened in {seconds:.2f} s")
    finally:
        driver.quit()
        shutil.rmtree(folder, ignore_errors=True)
    print("viewer in the browser: ok")


if __name__ == "__main__":
    sys.exit(main())
