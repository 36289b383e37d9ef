"""Belief functions from Python: round trip against the C++ CLI (`aags belief --json`),
hand-computed cases of docs/ALGORITHMS.md §2-§5, and parameter errors."""
import json
import math
import subprocess

import numpy as np
import pytest

import aags


def cli_belief(cli, counts, values=None, epsilon=None, model=None, confidence=None, k_max=None, method=None):
    args = [cli, "belief", "--counts", ",".join(map(str, counts)), "--json"]
    if values is not None:
        args += ["--values", ",".join(repr(float(v)) for v in values)]
    if epsilon is not None:
        args += ["--epsilon", repr(epsilon)]
    if model is not None:
        args += ["--confidence-model", model]
    if confidence is not None:
        args += ["--confidence", repr(confidence)]
    if k_max is not None:
        args += ["--k-max", str(k_max)]
    if method is not None:
        args += ["--dist2belief", method]
    run = subprocess.run(args, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


CASES = [
    dict(counts=[4, 3, 2, 1], values=[1, 2, 3, 4]),
    dict(counts=[10]),
    dict(counts=[5, 5], epsilon=0.1, model="hoeffding", values=[0, 10]),
    dict(counts=[7, 0, 3], epsilon=0.3, model="paper"),
    dict(counts=[3, 3, 2, 2], method="pinv", values=[-1, 0, 2, 5]),
    dict(counts=[1, 2, 3], confidence=0.8, values=[3, 1, 2]),
    # 14 outcomes > k_max = 12: the least frequent are merged into one cell.
    dict(counts=[9, 8, 7, 6, 5, 5, 4, 4, 3, 3, 2, 2, 1, 1], values=list(range(14))),
    dict(counts=[6, 1, 1, 1, 1], k_max=3, values=[5, 4, 3, 2, 1]),
]


@pytest.mark.parametrize("case", CASES, ids=lambda c: ",".join(map(str, c["counts"])))
def test_dist2belief_matches_the_cli(cli, case):
    expected = cli_belief(cli, **case)
    n = len(case["counts"])
    belief = aags.dist2belief(
        case["counts"],
        epsilon=case.get("epsilon", 0.2),
        confidence_model=case.get("model", "logistic"),
        confidence=case.get("confidence"),
        k_max=case.get("k_max", 12),
        method=case.get("method", "nonneg"),
    )
    assert belief.confidence == pytest.approx(expected["confidence"], rel=1e-12, abs=1e-15)
    frame = tuple(range(n)) + ("L", "U")
    cli_sets = [frame if f["outcomes"] == "frame" else tuple(f["outcomes"]) for f in expected["focal_sets"]]
    assert belief.focal_sets == cli_sets
    assert isinstance(belief.masses, np.ndarray) and belief.masses.dtype == np.float64
    np.testing.assert_allclose(belief.masses, [f["mass"] for f in expected["focal_sets"]], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(belief.bel, expected["bel"], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(belief.pl, expected["pl"], rtol=1e-12, atol=1e-15)
    assert belief.merged == (n > case.get("k_max", 12))
    if "values" in case:
        lower, upper = belief.expectation(case["values"])
        assert lower == pytest.approx(expected["lower"], rel=1e-12, abs=1e-12)
        assert upper == pytest.approx(expected["upper"], rel=1e-12, abs=1e-12)


def test_paper_worked_example():
    # docs/ALGORITHMS.md §2: m({s1,s2}) = 0.6, m({s1}) = 0.1, m({s2}) = 0.3.
    m = aags.MassFunction(2, {(0, 1): 0.6, (0,): 0.1, (1,): 0.3})
    assert m.belief([0]) == pytest.approx(0.1)
    assert m.plausibility([0]) == pytest.approx(0.7)
    assert m.belief([1]) == pytest.approx(0.3)
    assert m.plausibility([1]) == pytest.approx(0.9)
    assert m.total_mass() == pytest.approx(1.0)
    assert sorted(m.focal_sets) == [(0,), (0, 1), (1,)]
    # Values q = (2, 10): E_lower = 0.6·2 + 0.1·2 + 0.3·10, E_upper = 0.6·10 + 0.1·2 + 0.3·10.
    assert m.expectation([2, 10]) == pytest.approx((4.4, 9.2))
    # Discounting with c = 0.5: every mass halves, the frame {0, 1, L, U} gets 0.5.
    m.discount(0.5)
    assert m.mass_of((0, 1, "L", "U")) == pytest.approx(0.5)
    assert m.frame == (0, 1, "L", "U")
    # The frame holds L and U: it contributes V_min to the lower and V_max to the upper.
    lower, upper = m.expectation([2, 10], v_min=-4, v_max=20)
    assert lower == pytest.approx(0.5 * 4.4 + 0.5 * -4)
    assert upper == pytest.approx(0.5 * 9.2 + 0.5 * 20)


def test_dist2belief_closed_forms():
    eps = 0.2
    # k = 2 unclipped: the pair gets ε (docs/ALGORITHMS.md §3), Bel_i = p_i - ε/2.
    b = aags.dist2belief([5, 5], epsilon=eps, confidence=1.0)
    assert dict(zip(b.focal_sets, b.masses)) == pytest.approx({(0,): 0.4, (1,): 0.4, (0, 1): eps})
    # k = 3 unclipped: every pair ε/2, the triple 0.
    b = aags.dist2belief([1, 1, 1], epsilon=eps, confidence=1.0)
    masses = dict(zip(b.focal_sets, b.masses))
    for pair in [(0, 1), (0, 2), (1, 2)]:
        assert masses[pair] == pytest.approx(eps / 2)
    assert masses.get((0, 1, 2), 0.0) == pytest.approx(0.0, abs=1e-12)
    # k = 4 unclipped: nonneg puts ε/(k-1) on every pair; the literal pseudo-inverse gives
    # pairs 4ε/13, triples ε/13 and the full set -2ε/13 (docs/ALGORITHMS.md §3 step 4).
    b = aags.dist2belief([1, 1, 1, 1], epsilon=eps, confidence=1.0)
    for s, m in zip(b.focal_sets, b.masses):
        assert m == pytest.approx(eps / 3 if len(s) == 2 else (0.25 - eps / 2 if len(s) == 1 else 0.0), abs=1e-12)
    b = aags.dist2belief([1, 1, 1, 1], epsilon=eps, confidence=1.0, method="pinv")
    by_size = {1: 0.25 - eps / 2, 2: 4 * eps / 13, 3: eps / 13, 4: -2 * eps / 13}
    for s, m in zip(b.focal_sets, b.masses):
        assert m == pytest.approx(by_size[len(s)], abs=1e-12)
    # k = 1: 1 - Bel_1 = ε/2 goes to the frame, then discounting by c = 0.8.
    b = aags.dist2belief([10], epsilon=eps, confidence=0.8)
    assert dict(zip(b.focal_sets, b.masses)) == pytest.approx({(0,): 0.8 * 0.9, (0, "L", "U"): 1 - 0.8 * 0.9})
    # Expectations by hand: [5, 5], c = 0.5, values (0, 10), V_min = -5, V_max = 20.
    b = aags.dist2belief([5, 5], epsilon=eps, confidence=0.5)
    assert b.expectation([0, 10], v_min=-5, v_max=20) == pytest.approx((0.5 * 4 + 0.5 * -5, 0.5 * 6 + 0.5 * 20))
    assert b.lower_expectation([0, 10], v_min=-5) == pytest.approx(-0.5)
    assert b.upper_expectation([0, 10], v_max=20) == pytest.approx(13.0)
    assert b.belief([0]) == pytest.approx(0.2)
    assert b.plausibility([0]) == pytest.approx(0.5 * 0.6 + 0.5)


def test_confidence_models_match_their_formulas():
    eps, n = 0.2, 20
    k_l = eps * math.log(1 / ((2 / 3) * (1 - eps)) + 0.5)
    assert aags.confidence("logistic", eps, n) == pytest.approx(1.5 / (1 + math.exp(-k_l * n)) - 0.5, rel=1e-12)
    assert aags.confidence("hoeffding", eps, n, outcomes=3) == pytest.approx(
        max(0.0, 1 - 6 * math.exp(-n * eps**2 / 2)), abs=1e-12)
    k_p = eps * math.log(1.5 * (1 - eps) + 1 / 3) ** 2
    assert aags.confidence("paper", eps, n) == pytest.approx(1 - (math.exp(-k_p * n) + 1 / 6) / 1.25, rel=1e-12)
    # samples_needed is the whole N with c(N) >= c_req > c(N - 1).
    for model in ["logistic", "hoeffding", "paper"]:
        needed = aags.samples_needed(model, eps, 0.8)
        assert aags.confidence(model, eps, needed) >= 0.8 > aags.confidence(model, eps, needed - 1)
    # The paper's model never reaches 13/15 (docs/ALGORITHMS.md §4).
    assert aags.samples_needed("paper", eps, 0.9) is None
    model = aags.ConfidenceModel("logistic")
    assert model.name == "logistic"
    assert model.confidence(eps, n) == aags.confidence("logistic", eps, n)
    assert set(aags.confidence_models()) >= {"paper", "logistic", "hoeffding", "calibrated"}


def test_hurwicz():
    assert aags.hurwicz(1.0, 3.0, 0.25) == pytest.approx(1.5)
    assert aags.hurwicz(1.0, 3.0, 0.0) == 1.0 and aags.hurwicz(1.0, 3.0, 1.0) == 3.0
    np.testing.assert_allclose(aags.hurwicz(np.array([0.0, 1.0]), np.array([2.0, 5.0]), 0.5), [1.0, 3.0])
    # Robust picks the best lower bound, optimistic the best upper.
    bounds = [(0.0, 10.0), (2.0, 3.0)]
    assert aags.hurwicz_argmax(bounds, 0.0) == 1
    assert aags.hurwicz_argmax(bounds, 1.0) == 0
    with pytest.raises(ValueError, match=r"alpha = 1.5 is invalid: must be in \[0, 1\]"):
        aags.hurwicz(0.0, 1.0, 1.5)


def test_bad_belief_parameters_raise_value_error():
    with pytest.raises(ValueError, match=r"epsilon = 0 is invalid: must be in \(0, 1\]"):
        aags.dist2belief([1, 2], epsilon=0)
    with pytest.raises(aags.InvalidArgument, match="k_max = 20 is invalid"):
        aags.dist2belief([1, 2], k_max=20)
    with pytest.raises(ValueError, match="model = bogus is invalid: expected one of paper, logistic"):
        aags.dist2belief([1, 2], confidence_model="bogus")
    with pytest.raises(ValueError, match="at least one sample is needed"):
        aags.dist2belief([0, 0])
    with pytest.raises(ValueError, match="counts = -1 is invalid"):
        aags.dist2belief([3, -1])
    with pytest.raises(ValueError, match="method"):
        aags.dist2belief([1, 2], method="lstsq")
    with pytest.raises(ValueError, match="confidence = 2 is invalid"):
        aags.dist2belief([1, 2], confidence=2)
    with pytest.raises(ValueError, match="expected one value per outcome"):
        aags.dist2belief([1, 2]).expectation([1, 2, 3])
    with pytest.raises(ValueError, match="v_min = 5 is invalid"):
        aags.dist2belief([1, 2]).expectation([1, 2], v_min=5)
    with pytest.raises(ValueError, match="samples = -1 is invalid"):
        aags.confidence("logistic", 0.2, -1)
    assert issubclass(aags.InvalidArgument, ValueError)
