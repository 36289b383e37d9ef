#!/usr/bin/env python3
"""Writes the hand-made seed corpora of the libFuzzer harnesses into fuzz/corpus/.

The byte layouts are documented at the top of each harness (fuzz/*_fuzz.cpp): little-endian
fields read from the front, zeros once the input ends. Run from anywhere:
    /usr/bin/python3 fuzz/make_seeds.py
It only (re)writes the files named here; reproducers of fixed findings
(fuzz/corpus/<harness>/regression-*) and other files are left alone.
"""
import math
import pathlib
import shutil
import struct

ROOT = pathlib.Path(__file__).resolve().parent
CORPUS = ROOT / "corpus"
CONFIGS = ROOT.parent / "configs"


def u8(v): return struct.pack("<B", v)
def u16(v): return struct.pack("<H", v)
def u32(v): return struct.pack("<I", v)
def u64(v): return struct.pack("<Q", v)
def f64(v): return struct.pack("<d", v)


# ---- dist2belief_fuzz ---------------------------------------------------------------------
MODELS = {"paper": 0, "logistic": 1, "hoeffding": 2, "calibrated": 3}


def epsilon_code(eps):
    """u with eps = ((u mod 2^53) + 1) / 2^53."""
    return max(0, round(eps * 2**53) - 1)


def dist2belief(counts, eps=0.2, k_max=12, model="logistic", pinv=False, confidence=None,
                raw_eps=None, raw_k_max=None, raw_confidence=None, wide=False, scale=12, values=None):
    flags = MODELS[model] | (4 if pinv else 0)
    if confidence is not None or raw_confidence is not None:
        flags |= 8
    out = b""
    if raw_eps is not None:
        flags |= 16
        out += f64(raw_eps)
    else:
        out += u64(epsilon_code(eps))
    if raw_k_max is not None:
        flags |= 32
        out += struct.pack("<b", raw_k_max)
    else:
        out += u8(k_max - 2)
    if raw_confidence is not None:
        flags |= 64
        out += f64(raw_confidence)
    else:
        out += u64(round((confidence or 0.0) * 65535))
    out += u8(len(counts))
    if wide:
        flags |= 128
        out += b"".join(u64(n) for n in counts)
    else:
        out += b"".join(u32(n) for n in counts)
    out += u8(scale)
    values = values if values is not None else [(37 * i + 11) % 256 for i in range(len(counts))]
    out += bytes(values)
    return u8(flags) + out


DIST2BELIEF = {
    "paper_example_4_3_2_1": dist2belief([4, 3, 2, 1]),
    "paper_example_pinv": dist2belief([4, 3, 2, 1], pinv=True),
    "single_outcome": dist2belief([10]),
    "zeros_among_counts": dist2belief([0, 5, 0, 0, 3]),
    "merged_k20": dist2belief([(7 * i * i + 3) % 50 for i in range(20)], k_max=12),
    "merged_k64_huge_counts": dist2belief([(i * 104729 * 7919) % 1_000_000_001 for i in range(64)], k_max=16),
    "k16_all_1e9": dist2belief([1_000_000_000] * 16, k_max=16, model="hoeffding"),
    "epsilon_one": dist2belief([3, 1], eps=1.0, model="paper"),
    "epsilon_tiny": dist2belief([3, 1, 1], eps=2**-53, model="calibrated"),
    "k12_calibrated": dist2belief(list(range(1, 13)), model="calibrated"),
    "k13_hoeffding_pinv": dist2belief(list(range(1, 14)), model="hoeffding", pinv=True),
    "fixed_confidence_zero": dist2belief([2, 2, 1], confidence=0.0),
    "fixed_confidence_half": dist2belief([2, 2, 1, 9, 4], confidence=0.5, pinv=True),
    "fixed_confidence_one": dist2belief([1, 1, 1, 1, 1, 1], confidence=1.0),
    "tiny_values": dist2belief([5, 4, 3], scale=0),
    "huge_values": dist2belief([5, 4, 3], scale=24),
    # invalid input: must throw aags::InvalidArgument
    "invalid_no_counts": dist2belief([]),
    "invalid_all_zero": dist2belief([0, 0, 0]),
    "invalid_epsilon_zero": dist2belief([1, 2], raw_eps=0.0),
    "invalid_epsilon_above_one": dist2belief([1, 2], raw_eps=1.5),
    "invalid_epsilon_nan": dist2belief([1, 2], raw_eps=math.nan),
    "invalid_k_max_1": dist2belief([1, 2], raw_k_max=1),
    "invalid_k_max_17": dist2belief([1, 2], raw_k_max=17),
    "invalid_confidence_negative": dist2belief([1, 2], raw_confidence=-0.1),
    "invalid_confidence_nan": dist2belief([1, 2], raw_confidence=math.nan),
    "invalid_count_overflow": dist2belief([2**63, 2**63, 1], wide=True),
    "wide_counts_no_overflow": dist2belief([2**62, 2**62, 5], wide=True),
}


# ---- kl_ball_fuzz -------------------------------------------------------------------------
def radius_code(radius):
    if radius == 0:
        return 0
    if math.isinf(radius):
        return 65535
    return min(65534, max(1, round((math.log10(radius) + 14) * 65535 / 20)))


def kl_ball(weights, values, radius=0.1, exponent=0, raw_p=None, raw_radius=None, raw_values=None,
            empty=False, short_values=False):
    flags = (2 if raw_p is not None else 0) | (4 if raw_radius is not None else 0) | \
        (8 if raw_values is not None else 0) | (32 if empty else 0) | (64 if short_values else 0)
    k = len(raw_p) if raw_p is not None else len(weights)
    out = u8(flags)
    if not empty:
        out += u8((k - 1) % 64)
    out += f64(raw_radius) if raw_radius is not None else u16(radius_code(radius))
    out += u8(exponent + 100)
    out += b"".join(f64(p) for p in raw_p) if raw_p is not None else b"".join(u16(w) for w in weights)
    vals = raw_values if raw_values is not None else values
    if short_values:
        vals = vals[:-1]
    if raw_values is not None:
        out += b"".join(f64(v) for v in vals)
    else:
        out += b"".join(struct.pack("<h", round(v * 32767)) for v in vals)
    return out


KL_BALL = {
    "three_outcomes_unseen_best": kl_ball([1, 1, 0], [0.0, 0.5, 1.0], radius=0.1),
    "three_outcomes_seen_best": kl_ball([1, 2, 1], [0.0, 0.5, 1.0], radius=0.1),
    "radius_zero": kl_ball([3, 1], [-1.0, 1.0], radius=0),
    "radius_infinite": kl_ball([3, 1, 0], [-1.0, 0.2, 1.0], radius=math.inf),
    "radius_tiny": kl_ball([3, 1], [-1.0, 1.0], radius=1e-14),
    "radius_huge": kl_ball([3, 1, 5], [-1.0, 1.0, 0.3], radius=1e6),
    "equal_values": kl_ball([1, 2, 3], [0.5, 0.5, 0.5], radius=0.3),
    "equal_support_values_better_unseen": kl_ball([1, 2, 0], [0.5, 0.5, 0.9], radius=0.3),
    "single_outcome": kl_ball([7], [0.25], radius=1.0),
    "k64": kl_ball([(i * 37) % 11 for i in range(64)], [((i * 13) % 64) / 63 - 0.5 for i in range(64)], radius=0.05),
    "huge_magnitude": kl_ball([1, 1, 1], [-1.0, 0.5, 1.0], radius=0.2, exponent=100),
    "tiny_magnitude": kl_ball([1, 1, 1], [-1.0, 0.5, 1.0], radius=0.2, exponent=-100),
    # invalid input: must throw aags::InvalidArgument
    "invalid_empty": kl_ball([], [], empty=True),
    "invalid_sizes_differ": kl_ball([1, 1], [0.0, 1.0], short_values=True),
    "invalid_negative_p": kl_ball(None, [0.0, 1.0], raw_p=[1.5, -0.5]),
    "invalid_p_sum": kl_ball(None, [0.0, 1.0], raw_p=[0.5, 0.4]),
    "invalid_radius_negative": kl_ball([1, 1], [0.0, 1.0], raw_radius=-1.0),
    "invalid_radius_nan": kl_ball([1, 1], [0.0, 1.0], raw_radius=math.nan),
    "invalid_value_inf": kl_ball([1, 1], None, raw_values=[0.0, math.inf]),
    "raw_values_near_double_max": kl_ball([1, 1], None, raw_values=[-1e308, 1e308]),
}


# ---- study_config_fuzz ----------------------------------------------------------------------
STUDY = {
    "env_grid": '{"size": 5, "slip_prob": 0.1, "start": [0, 0], "goal": [4, 4], "seed": 3}',
    "env_sailing": '{"size": [8, 6], "wind_change_prob": 0.2, "rudder": "broken", "initial_wind": 3}',
    "planner_aags": '{"alpha": 0.5, "budget": 50, "horizon": 8, "epsilon": 0.2}',
    "planner_uct": '{"c": 8, "rollout": 5, "budget": 40}',
    "study_grid_sweep": '{"env": "grid_world", "env_config": {"size": 4}, "trials": 2, "steps": 3, "master_seed": 1,'
                        ' "planners": [{"label": "A {alpha} {budget}", "planner": "aags",'
                        ' "sweep": {"alpha": [0, 1], "budget": [10, 20]}}]}',
    "study_unknown_key": '{"env": "sailing", "trails": 3, "planners": []}',
    "study_wrong_types": '{"env": 3, "trials": "many", "planners": {"label": 1}}',
    "study_bad_label": '{"env": "grid_tunnel", "planners": [{"label": "", "planner": "uct"}]}',
    "malformed": '{"env": "sailing", "trials": 3,,}',
    "study_truth_gamma": '{"env": "grid_world", "env_config": {"size": 4}, "trials": 2, "mode": "decisions",'
                         ' "master_seed": 1, "gamma": 0.9, "planners": [{"planner": "uct", "sweep": {"budget": [10, 20]}}]}',
    "study_truth_gambler": '{"env": "gambler", "env_config": {"goal": 8, "start": 3}, "trials": 2, "steps": 5,'
                           ' "master_seed": 1, "gamma": 0.9, "planners": [{"planner": "aags", "sweep": {"alpha": [0, 1]}}]}',
    "study_bad_gamma": '{"env": "grid_world", "trials": 1, "master_seed": 1, "gamma": 1.0, "planners": [{"planner": "uct"}]}',
    # External models: "python:" has no provider in the harness, "model:" the stand-in's.
    "study_python_model": '{"env": "python:my_sim:make_model", "env_config": {"size": 4}, "trials": 2, "master_seed": 1,'
                          ' "steps": 5, "planners": [{"planner": "uct"}]}',
    "study_python_bad_form": '{"env": "python:", "trials": 1, "master_seed": 1, "planners": [{"planner": "uct"}]}',
    "study_model_start": '{"env": "model:walk", "env_config": {"time_limit": 7, "x": [1, 2]}, "start": [0, [1, "a"]],'
                         ' "trials": 3, "master_seed": 2, "planners": [{"planner": "aags", "sweep": {"alpha": [0, 1]}}]}',
    "study_model_no_limit": '{"env": "model:walk", "env_config": {"seed": 3}, "trials": 1, "master_seed": 1,'
                            ' "planners": [{"planner": "uct"}]}',
    "study_builtin_start": '{"env": "sailing", "start": [1, 2], "trials": 1, "master_seed": 1, "planners": [{"planner": "uct"}]}',
}


# ---- textbook_config_fuzz -------------------------------------------------------------------
# One JSON document, handed to every textbook environment's table (a key of one is unknown to
# the others, so each seed exercises one environment's accepting path and the rest's errors).
TEXTBOOK = {
    "empty": "{}",
    "frozenlake_8x8": '{"map": "8x8", "slippery": true, "time_limit": null, "seed": 4}',
    "frozenlake_custom": '{"map": ["SFH", "FFG", "HFF"], "slippery": false, "time_limit": 7}',
    "frozenlake_two_starts": '{"map": ["SS", "FG"]}',
    "frozenlake_ragged": '{"map": ["SFF", "G"]}',
    "frozenlake_bad_letter": '{"map": ["SX", "FG"], "slippery": 1}',
    "gambler_small": '{"goal": 16, "p_heads": 0.4, "start": 5, "time_limit": 50}',
    "gambler_edges": '{"goal": 2, "p_heads": 0.999999, "start": 1}',
    "gambler_bad_start": '{"goal": 10, "start": 10}',
    "riverswim_long": '{"states": 40, "time_limit": 20}',
    "riverswim_two": '{"states": 2}',
    "sixarms": '{"time_limit": 1, "seed": 18446744073709551615}',
    "cliff_slip": '{"slip": 0.25, "time_limit": 30}',
    "cliff_slip_one": '{"slip": 1}',
    "corridor_loose": '{"cells": 5, "push": 0.5, "reward_min": -2}',
    "corridor_bad": '{"cells": 1, "push": 1, "reward_min": -0.5}',
    "not_an_object": '[1, 2]',
    "wrong_types": '{"map": 4, "goal": "x", "states": 2.5, "slip": null}',
}


# ---- submit_script_fuzz --------------------------------------------------------------------
# Byte 0: bit 0 PBS, bits 1-3 shards - 1, bit 4 --trials; the rest is the value.
def submit(value, pbs=False, shards=4, trials=False):
    return u8((1 if pbs else 0) | ((shards - 1) << 1) | (16 if trials else 0)) + value.encode()


SUBMIT = {
    "plain_path": submit("/home/u/configs/sailing-quick.json"),
    "empty": submit(""),
    "spaces_and_quotes": submit("/tmp/my study/it's \"quoted\".json", trials=True),
    "newline": submit("/tmp/a\nrm -rf /tmp/x\n.json"),
    "command_substitution": submit("$(touch /tmp/pwned)", pbs=True),
    "backticks_semicolon": submit("`touch /tmp/pwned`; touch /tmp/pwned2 && echo | cat", shards=1),
    "sbatch_arg": submit("--comment=a b 'c' \"d\" $HOME ${x:-y} \\ * ? [a] ~ # % =", pbs=True, shards=8),
    "only_quotes": submit("''''\\'\\"),
    "nul_byte": u8(0) + b"a\x00b",
    "high_bytes": u8(2) + bytes(range(128, 256)),
}


def write(harness, seeds):
    directory = CORPUS / harness
    directory.mkdir(parents=True, exist_ok=True)
    for name, data in seeds.items():
        (directory / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def main():
    write("dist2belief_fuzz", DIST2BELIEF)
    write("kl_ball_fuzz", KL_BALL)
    write("study_config_fuzz", STUDY)
    write("submit_script_fuzz", SUBMIT)
    write("textbook_config_fuzz", TEXTBOOK)
    for config in sorted(CONFIGS.glob("*.json")):
        shutil.copyfile(config, CORPUS / "study_config_fuzz" / ("config_" + config.name))


if __name__ == "__main__":
    main()
