"""planner.last_graph(): the decision graph of the last plan() (docs/INSPECT.md) for a Python
simulator (states summarised by repr) and a built-in environment (poses), its agreement with
the Decision, and the inspector page made from it by `aags inspect`, markup in reprs included."""
import json
import re
import subprocess

import pytest

import aags


class Coin:
    """From "start": action 0 pays 0.5 and ends; action 1 pays 1 or 0 with probability 1/2 and
    ends in one of two states whose reprs are markup."""

    reward_bounds = (0.0, 1.0)

    def actions(self, state):
        return [0, 1] if state == "start" else []

    def step(self, state, action, rng):
        if action == 0:
            return Markup(2), 0.5, True
        k = int(rng.random() < 0.5)
        return Markup(k), float(k), True


MARKUP = ["</script><script>window.pwned = 1</script>", "<img src=x onerror=alert(1)>", "plain & simple"]


class Markup:
    def __init__(self, k):
        self.k = k

    def __eq__(self, other):
        return isinstance(other, Markup) and other.k == self.k

    def __hash__(self):
        return hash(("markup", self.k))

    def __repr__(self):
        return MARKUP[self.k]


def test_last_graph_of_a_python_simulator():
    planner = aags.AAGS(Coin(), budget=60, seed=2)
    with pytest.raises(ValueError, match="no decision to show"):
        planner.last_graph()
    decision = planner.plan("start")
    graph = planner.last_graph()
    assert graph["schema_version"] == 1
    assert graph["planner"] == "aags"
    assert graph["decision"]["action"] == decision.action
    assert graph["environment"] is None
    # The root and the three terminal successors.
    assert len(graph["nodes"]) == decision.nodes == 4
    texts = sorted(node["state"]["text"] for node in graph["nodes"])
    assert texts == sorted(["'start'"] + MARKUP)
    root = graph["nodes"][graph["root"]]
    assert root["depth"] == 0 and root["state"]["text"] == "'start'"
    root_edges = [graph["edges"][e] for e in root["edges"]]
    assert [e["action"] for e in root_edges] == [0, 1]
    for e, stats in zip(root_edges, decision.actions):
        assert e["count"] == stats.count
        assert e["lower"] == pytest.approx(stats.lower, abs=1e-12)
        assert e["upper"] == pytest.approx(stats.upper, abs=1e-12)
        assert e["value"] == pytest.approx(stats.value, abs=1e-12)
        assert sum(s["count"] for s in e["successors"]) == e["count"]
        belief = e["belief"]
        total = belief["frame_mass"] + sum(f["mass"] for f in belief["focal_sets"])
        assert total == pytest.approx(1.0, abs=1e-12)
    planner.reset()
    with pytest.raises(ValueError):
        planner.last_graph()


def test_last_graph_of_sailing_has_poses_and_the_environment():
    env = aags.Sailing(size=10, seed=3)
    for make in (aags.AAGS, aags.UCT):
        planner = make(env, budget=80, seed=1)
        decision = planner.plan(env.initial_state)
        graph = planner.last_graph()
        assert len(graph["nodes"]) == decision.nodes
        assert graph["environment"]["name"] == "sailing"
        assert graph["environment"]["width"] == 10 and len(graph["environment"]["heading_vectors"]) == 8
        s = env.initial_state
        assert graph["nodes"][graph["root"]]["state"] == {"x": s.x, "y": s.y, "heading": s.heading}
        assert sum(e["count"] for e in graph["edges"] if e["node"] == graph["root"]) == sum(
            a.count for a in decision.actions)


def test_inspector_page_shows_reprs_as_text(cli, tmp_path):
    planner = aags.AAGS(Coin(), budget=60, seed=2)
    planner.plan("start")
    graph_file = tmp_path / "coin.json"
    graph_file.write_text(json.dumps(planner.last_graph()))
    page = tmp_path / "coin.html"
    run = subprocess.run([cli, "inspect", str(graph_file), "--html", str(page)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    html = page.read_text()
    # No repr can close the data block or add an element: the markup is only in escaped JSON.
    assert "<img" not in html
    assert "window.pwned" in html and "<script>window.pwned" not in html
    data = re.search(r'<script type="application/json" id="aags-graph">(.*?)</script>', html, re.S).group(1)
    assert "<" not in data and ">" not in data and "&" not in data
    assert sorted(n["state"]["text"] for n in json.loads(data)["nodes"]) == sorted(["'start'"] + MARKUP)
