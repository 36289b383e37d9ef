#!/usr/bin/python3
"""The decision-graph inspector page in a real browser (headless Chromium through
chromedriver and Debian's python3-selenium; docs/INSPECT.md).

    inspector_browser_test.py --cli build/aags --out build/inspect

1. `aags plan` writes the graph of one AAGS decision on sailing (budget 500) and
   `aags inspect` renders it; Chromium loads the page from the file (no network) and the
   test checks the DOM: one row per root action with its Q- .. Q+ interval, expanding a node
   shows its edges and their successors, "Expand next level" opens the next level, and
   clicking a sampled edge shows a belief function whose masses (with the frame) sum to 1.
   The console must have no errors. A screenshot goes to OUT/inspector.png. GBOP's and UCT's
   graphs (grid tunnel) render without console errors too.
2. Escaping: a graph whose state texts hold `</script>` and `<img src=x onerror=alert(1)>`
   (a Python simulator's reprs, through aags.AAGS(...).last_graph(), when the module is
   importable; otherwise the same texts put into the CLI's graph) renders them as text:
   no <img> element, no alert, the text visible in the tree.

Exit 77 (ctest's SKIP_RETURN_CODE) when Chromium, chromedriver or selenium is missing; any
failed check exits 1.
"""
import argparse
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
EVIL = ["</script><b>bold</b>", "<img src=x onerror=alert(1)>"]


def skip(reason):
    print(f"SKIP: {reason}")
    sys.exit(SKIP)


class Failure(Exception):
    pass


def check(condition, what):
    if not condition:
        raise Failure(what)
    print(f"ok: {what}")


def start_browser(profile):
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        skip("python3-selenium is not installed (scripts/test.sh installs it)")
    for path in (CHROMIUM, CHROMEDRIVER):
        if not os.access(path, os.X_OK):
            skip(f"{path} is missing (Debian packages chromium, chromium-driver; scripts/test.sh installs them)")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 f"--user-data-dir={profile}", "--window-size=1400,1700"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=options)


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise Failure(f"{' '.join(command)} exited {result.returncode}: {result.stderr.strip()}")
    return result.stdout


def console_errors(driver):
    return [entry for entry in driver.get_log("browser") if entry.get("level") == "SEVERE"]


def check_sailing_page(driver, graph, page, screenshot):
    from selenium.webdriver.common.by import By
    driver.get(page.as_uri())
    root = graph["nodes"][graph["root"]]
    rows = driver.find_elements(By.CSS_SELECTOR, "#root-actions .root-action")
    check(len(rows) == len(root["edges"]), f"{len(rows)} root-action rows for {len(root['edges'])} root edges")
    chosen = driver.find_elements(By.CSS_SELECTOR, "#root-actions .root-action.chosen")
    check(len(chosen) == 1 and chosen[0].get_attribute("data-action") == str(graph["decision"]["action"]),
          "the chosen action is marked")
    for row in rows:
        edge = graph["edges"][int(row.get_attribute("data-edge"))]
        if edge["lower"] is not None:
            check(len(row.find_elements(By.CSS_SELECTOR, ".interval")) == 1 and
                  len(row.find_elements(By.CSS_SELECTOR, ".hmark")) == 1,
                  f"root action {edge['action']} shows its interval and H mark")

    # The root is expanded on load: its edges, and under each its successors.
    root_item = driver.find_element(By.CSS_SELECTOR, "#tree > ul > li.node")
    edge_items = root_item.find_elements(By.CSS_SELECTOR, ":scope > ul.edges > li.edge")
    check(len(edge_items) == len(root["edges"]), "the expanded root lists its edges")
    # Expand a child that has actions.
    target = None
    for item in edge_items:
        edge = graph["edges"][int(item.get_attribute("data-edge"))]
        for child in item.find_elements(By.CSS_SELECTOR, ":scope > ul.children > li.node"):
            if graph["nodes"][int(child.get_attribute("data-node"))]["edges"]:
                target = child
                break
        if target:
            break
    check(target is not None, "a child of the root with actions is shown")
    node = graph["nodes"][int(target.get_attribute("data-node"))]
    check(not target.find_elements(By.CSS_SELECTOR, ":scope > ul.edges"), "a collapsed node has no child rows yet (lazy)")
    target.find_element(By.CSS_SELECTOR, ":scope > .row > .toggle").click()
    shown_edges = target.find_elements(By.CSS_SELECTOR, ":scope > ul.edges > li.edge")
    shown_children = target.find_elements(By.CSS_SELECTOR, ":scope > ul.edges > li.edge > ul.children > li.node")
    expected_children = sum(len(graph["edges"][e]["successors"]) for e in node["edges"])
    check(len(shown_edges) == len(node["edges"]) and len(shown_children) == expected_children,
          f"expanding node {node['id']} shows its {len(node['edges'])} edges and {expected_children} successors")

    before = driver.execute_script("return document.querySelectorAll('#tree li.node').length")
    driver.find_element(By.ID, "expand-level").click()
    after = driver.execute_script("return document.querySelectorAll('#tree li.node').length")
    check(after > before, f"'Expand next level' adds node rows ({before} -> {after})")
    poses = driver.find_elements(By.CSS_SELECTOR, "#grid-panel svg .pose")
    check(len(poses) > 0, f"the sailing panel draws {len(poses)} poses of the shown nodes")

    # Click the most sampled root edge: its belief function.
    sampled = max((graph["edges"][e] for e in root["edges"]), key=lambda e: e["count"])
    check(sampled["belief"] is not None, "the most sampled root edge has a belief function")
    driver.find_element(By.CSS_SELECTOR, f"#root-actions .root-action[data-edge='{sampled['id']}']").click()
    masses = [float(td.get_attribute("data-mass"))
              for td in driver.find_elements(By.CSS_SELECTOR, "#belief-table td.mass")]
    check(len(masses) == len(sampled["belief"]["focal_sets"]) + 1, f"{len(masses)} masses shown (focal sets and frame)")
    check(math.isclose(sum(masses), 1.0, abs_tol=1e-9), f"the shown masses sum to 1 ({sum(masses):.15f})")
    frame = driver.find_element(By.CSS_SELECTOR, "#belief-table tr.frame td.mass")
    check(math.isclose(float(frame.get_attribute("data-mass")), sampled["belief"]["frame_mass"], rel_tol=1e-12),
          "the frame's mass is shown")
    # An edge in the tree is clickable too.
    driver.find_element(By.CSS_SELECTOR, "#tree li.edge > .edge-row").click()
    check(driver.find_element(By.ID, "details").get_attribute("data-edge") is not None, "a tree edge shows its details")
    driver.find_element(By.CSS_SELECTOR, f"#root-actions .root-action[data-edge='{sampled['id']}']").click()
    driver.save_screenshot(str(screenshot))
    check(screenshot.stat().st_size > 10000, f"screenshot saved to {screenshot}")
    errors = console_errors(driver)
    check(not errors, f"no console errors ({errors})")
    # Responsiveness, reported (not a pass/fail criterion): "Expand next level" until every
    # node is open, timed in the page.
    timing = driver.execute_script("""
        const button = document.getElementById('expand-level'), t0 = performance.now();
        let clicks = 0, rows = -1;
        while (clicks < 200 && rows !== document.querySelectorAll('#tree li.node').length) {
          rows = document.querySelectorAll('#tree li.node').length; button.click(); ++clicks;
        }
        return [performance.now() - t0, clicks, document.querySelectorAll('#tree li.node').length];""")
    print(f"info: expanding every level took {timing[0]:.0f} ms in {timing[1]} clicks, {timing[2]} node rows")
    check(not console_errors(driver), "no console errors after expanding everything")


def check_other_planners(driver, cli, out):
    """GBOP's and UCT's graphs (no belief functions; UCT has no bounds) render too."""
    from selenium.webdriver.common.by import By
    for planner in ("gbop", "uct"):
        graph_path, page = out / f"{planner}.json", out / f"{planner}.html"
        run([cli, "plan", "--env", "grid_tunnel", "--planner", planner, "--budget", "200", "--graph", str(graph_path)])
        run([cli, "inspect", str(graph_path), "--html", str(page)])
        graph = json.loads(graph_path.read_text())
        driver.get(page.as_uri())
        rows = driver.find_elements(By.CSS_SELECTOR, "#root-actions .root-action")
        check(len(rows) == len(graph["nodes"][graph["root"]]["edges"]), f"{planner}: one row per root action")
        driver.find_element(By.ID, "expand-level").click()
        rows[0].click()
        check(driver.find_element(By.ID, "details").get_attribute("data-edge") is not None, f"{planner}: an edge's details")
        check(not console_errors(driver), f"{planner}: no console errors")


def evil_graph_from_python(path):
    try:
        import aags
    except ImportError:
        return False

    class Evil:
        """A coin whose states' reprs are markup."""
        reward_bounds = (0.0, 1.0)

        def actions(self, state):
            return [0, 1] if state == "start" else []

        def step(self, state, action, rng):
            return (EvilState(int(rng.random() < 0.5)), float(action), True)

    class EvilState:
        def __init__(self, k):
            self.k = k

        def __eq__(self, other):
            return isinstance(other, EvilState) and other.k == self.k

        def __hash__(self):
            return hash(self.k)

        def __repr__(self):
            return EVIL[self.k]

    planner = aags.AAGS(Evil(), budget=40, seed=1)
    planner.plan("start")
    path.write_text(json.dumps(planner.last_graph()))
    return True


def check_escaping(driver, cli, out, graph_path):
    from selenium.common.exceptions import NoAlertPresentException
    from selenium.webdriver.common.by import By
    evil_path = out / "escaping.json"
    if evil_graph_from_python(evil_path):
        print("escaping: a Python simulator's reprs (aags.AAGS.last_graph())")
    else:
        print("escaping: the aags module is not importable; the texts are put into the CLI's graph")
        graph = json.loads(graph_path.read_text())
        root = graph["nodes"][graph["root"]]
        sampled = next(graph["edges"][e] for e in root["edges"] if graph["edges"][e]["successors"])
        root["state"] = {"text": EVIL[1]}
        graph["nodes"][sampled["successors"][0]["node"]]["state"] = {"text": EVIL[0]}
        evil_path.write_text(json.dumps(graph))
    page = out / "escaping.html"
    run([cli, "inspect", str(evil_path), "--html", str(page)])
    html = page.read_text()
    check("<img" not in html, "the page source holds no raw <img")
    driver.get(page.as_uri())
    try:
        driver.switch_to.alert
        raise Failure("an alert opened: markup from the graph ran")
    except NoAlertPresentException:
        pass
    check(driver.execute_script("return document.querySelectorAll('img, b').length") == 0,
          "no element was made from the graph's texts")
    texts = [e.text for e in driver.find_elements(By.CSS_SELECTOR, "#tree .state")]
    for text in EVIL:
        check(text in texts, f"the state text {text!r} is shown as text")
    check(not console_errors(driver), "no console errors on the escaping page")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    graph_path = out / "sailing.json"
    page = out / "sailing.html"
    run([args.cli, "plan", "--env", "sailing", "--planner", "aags", "--budget", "500", "--seed", "1",
         "--graph", str(graph_path)])
    run([args.cli, "inspect", str(graph_path), "--html", str(page)])
    graph = json.loads(graph_path.read_text())
    print(f"sailing graph: {len(graph['nodes'])} nodes, {len(graph['edges'])} edges")

    profile = tempfile.mkdtemp(prefix="aags-chromium-")
    driver = start_browser(profile)
    try:
        check_sailing_page(driver, graph, page, out / "inspector.png")
        check_other_planners(driver, args.cli, out)
        check_escaping(driver, args.cli, out, graph_path)
    except Failure as failure:
        print(f"FAILED: {failure}")
        return 1
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)
    print("inspector browser test: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
