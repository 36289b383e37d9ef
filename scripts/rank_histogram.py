#!/usr/bin/python3
"""How the first decision ranks by immediate reward, on replayable sailing start states
(docs/REPRODUCTION.md, "The released profile against the released code").

Draw start states (one per seed, the env_config of configs/sailing-quick.json), each with
its pose, goal and whole wind field, so that another implementation can replay them:

    PYTHONPATH=build/python /usr/bin/python3 scripts/rank_histogram.py draw --count 100 > states.json

Plan from each of them with a planner and count the rank of the chosen action by the
immediate reward of the first step (1 = the best; tied rewards share the better rank):

    PYTHONPATH=build/python /usr/bin/python3 scripts/rank_histogram.py plan states.json \
        --planner aags --config '{"profile": "released", "alpha": 0.5}' --seeds 3 [--jsonl out.jsonl] \
        [--env-config '{"wind_penalty": 0, "heading_wrap": "released"}'] [--rank-env-config '{}']

--env-config changes the env planned in (above: the released code's env as it runs), and
--rank-env-config the env whose immediate reward ranks the actions (default: the same).

Only states away from the goal (distance > goal_radius) are planned from: near the goal
the near-goal bonus makes the immediate reward the whole story. Sailing's reward is a
function of the state and the action (the departure cell's wind before it changes), so
each action's immediate reward is one step of the model, whatever the RNG.
"""
import argparse
import json
import math
import sys
import time

import aags

ENV_CONFIG = {"size": 40, "wind_change_prob": 0.1, "rudder": "broken", "goal_terminal": False}


def draw(args):
    env_config = dict(ENV_CONFIG, **json.loads(args.env_config))
    states = []
    for seed in range(args.first_seed, args.first_seed + args.count):
        env = aags.Sailing(**env_config, seed=seed)
        s = env.initial_state
        wind = env.wind_field(s)  # [y][x]
        digits = "".join(str(int(w)) for w in wind.reshape(-1))
        (x, y, h), (gx, gy) = s.pose, env.goal
        states.append({"seed": seed, "start": [x, y, h], "goal": [gx, gy], "wind": digits,
                       "off_goal": math.hypot(gx - x, gy - y) > env.config["goal_radius"]})
    json.dump({"env_config": env_config, "states": states}, sys.stdout, indent=None)
    sys.stdout.write("\n")


def replay(env_config, state):
    return aags.Sailing(**env_config, start=state["start"], goal=state["goal"], initial_wind=state["wind"])


def immediate_rewards(env, s):
    return [env.step(s, a, aags.Rng(0))[1] for a in env.actions(s)]


def rank_of(rewards, chosen):
    return 1 + sum(1 for r in rewards if r > rewards[chosen])


def plan(args):
    with open(args.states) as f:
        data = json.load(f)
    env_config = dict(data["env_config"], **json.loads(args.env_config))
    rank_config = dict(data["env_config"], **json.loads(args.rank_env_config)) if args.rank_env_config else None
    config = json.loads(args.config)
    planner_class = {"aags": aags.AAGS, "gbop": aags.GBOP, "uct": aags.UCT}[args.planner]
    out = open(args.jsonl, "w") if args.jsonl else None
    histogram = {}
    n = 0
    start_time = time.monotonic()
    for state in data["states"]:
        if not state.get("off_goal", True):
            continue
        env = replay(env_config, state)
        s = env.initial_state
        actions = env.actions(s)
        ranking = replay(rank_config, state) if rank_config is not None else env
        rewards = immediate_rewards(ranking, ranking.initial_state)
        for seed in range(args.seeds):
            planner = planner_class(env, dict(config, seed=seed))
            d = planner.plan(s)
            rank = rank_of(rewards, actions.index(d.action))
            histogram[rank] = histogram.get(rank, 0) + 1
            n += 1
            if out:
                out.write(json.dumps({"seed": state["seed"], "planner_seed": seed, "action": d.action, "rank": rank,
                                      "rewards": rewards, "samples": d.samples, "nodes": d.nodes}) + "\n")
    seconds = time.monotonic() - start_time
    shares = ", ".join(f"rank {r}: {histogram[r]} ({histogram[r] / n:.0%})" for r in sorted(histogram))
    ranked = f", ranked on {args.rank_env_config}" if args.rank_env_config else ""
    print(f"{args.planner} {json.dumps(config)} on {json.dumps(json.loads(args.env_config))}{ranked}: {n} decisions ({args.seeds} per state); {shares}; {seconds:.1f} s")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("draw", help="print COUNT seeded start states as JSON")
    d.add_argument("--count", type=int, default=100)
    d.add_argument("--first-seed", type=int, default=0)
    d.add_argument("--env-config", default="{}", help="JSON keys over configs/sailing-quick.json's env_config")
    p = sub.add_parser("plan", help="plan from each off-goal state of a states file; print the rank histogram")
    p.add_argument("states")
    p.add_argument("--planner", default="aags", choices=["aags", "gbop", "uct"])
    p.add_argument("--config", default="{}", help="planner config (JSON); seed is set per run")
    p.add_argument("--env-config", default="{}", help="JSON keys over the states file's env_config, e.g. "
                   '\'{"wind_penalty": 0, "heading_wrap": "released"}\' (the released code as it runs)')
    p.add_argument("--rank-env-config", help="rank by the immediate reward of this env instead (JSON keys over the "
                   "states file's env_config; '{}' = its own, e.g. the reward with the wind term)")
    p.add_argument("--seeds", type=int, default=1, help="planner seeds per state (0, 1, ...)")
    p.add_argument("--jsonl", help="write one line per decision here")
    args = parser.parse_args()
    draw(args) if args.command == "draw" else plan(args)


if __name__ == "__main__":
    main()
