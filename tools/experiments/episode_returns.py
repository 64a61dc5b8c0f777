#!/usr/bin/env python3
# The return each episode of saved eval runs would have earned under PPO's training reward, per run: the
# paper's per-cell form d * n_new * (E^4 + w) discounted by gamma per move, and the integral form
# (exposure_reward_integral, common/sim/mapping_env.hpp) with gamma 1. It tells which planner a learner that
# maximises the return prefers, without training one (docs/RESULTS.md, "The reward PPO maximises").
# Collisions are the moves whose path cell does not change. "past target": the building cells the successful
# episodes exposed beyond the target on their last step, which the per-cell form pays for.
#
#   python3 tools/experiments/episode_returns.py [--d 10] [--w 0.1] [--collision 2] [--gamma 0.99] RUN.json ...
#
# RUN.json: files from `surveyor eval --json` on the same maps (the target is each run's own).
import argparse, json, sys


def fail(message):
    sys.exit(f"episode_returns.py: {message}")


def episode_return(episode, target, d, w, collision, gamma, integral):
    curve, path = episode["exposure_curve"], episode["path"]
    n = episode["map"]["building_cells"]
    if len(curve) != len(path) or not curve:
        raise ValueError(f"map {episode['map_id']}: exposure_curve ({len(curve)}) and path ({len(path)}) lengths "
                         "disagree or are 0")
    if n < 1:
        raise ValueError(f"map {episode['map_id']}: building_cells {n} is below 1")
    potential = lambda e: min(e, target) ** 5 / 5 + w * min(e, target)
    total, discount = 0.0, 1.0
    for t in range(1, len(curve)):
        before, after = curve[t - 1], curve[t]
        if path[t] == path[t - 1]:
            reward = -1 - collision
        elif integral:
            reward = -1 + d * n * (potential(after) - potential(before))
        else:
            reward = -1 + d * round((after - before) * n) * (after ** 4 + w)
        total += discount * reward
        discount *= gamma
    return total


def main():
    p = argparse.ArgumentParser(description="returns of saved eval runs under PPO's training reward")
    p.add_argument("--d", type=float, default=10.0, help="exposure_reward_scale")
    p.add_argument("--w", type=float, default=0.1, help="exposure_reward_linear")
    p.add_argument("--collision", type=float, default=2.0, help="collision_penalty")
    p.add_argument("--gamma", type=float, default=0.99, help="discount per move of the per-cell column")
    p.add_argument("runs", nargs="+", help="eval --json files")
    a = p.parse_args()
    if not 0 < a.gamma <= 1:
        fail(f"--gamma {a.gamma} is outside (0, 1]")
    if a.d < 0 or a.w < 0 or a.collision < 0:
        fail("--d, --w and --collision must be >= 0")
    maps = None
    print(f"{'run':<40} {'success':>8} {'steps':>7} {'per-cell, gamma ' + str(a.gamma):>22} "
          f"{'per-cell, gamma 1':>18} {'integral, gamma 1':>18} {'past target':>12}")
    for name in a.runs:
        try:
            with open(name) as f:
                run = json.load(f)
        except OSError as e:
            fail(f"{name}: {e.strerror}")
        except json.JSONDecodeError as e:
            fail(f"{name}: not JSON ({e.msg} at line {e.lineno})")
        try:
            target, episodes = float(run["target"]), run["episodes"]
            ids = [e["map_id"] for e in episodes]
            if not episodes:
                fail(f"{name}: the run has no episodes")
            if maps is None:
                maps = ids
            elif ids != maps:
                fail(f"{name}: its maps are not those of {a.runs[0]} (compare runs on the same map set)")
            cols = [[episode_return(e, target, a.d, a.w, a.collision, g, integral) for e in episodes]
                    for g, integral in ((a.gamma, False), (1.0, False), (1.0, True))]
            steps = sum(e["steps"] for e in episodes) / len(episodes)
            successes = [e for e in episodes if e["success"]]
            success = len(successes) / len(episodes)
            past = [(e["exposure_curve"][-1] - target) * e["map"]["building_cells"] for e in successes]
        except (KeyError, TypeError, ValueError) as e:
            fail(f"{name}: not an eval --json run ({type(e).__name__}: {e})")
        means = [sum(c) / len(c) for c in cols]
        past_text = f"{sum(past) / len(past):.1f}" if past else "-"
        print(f"{name[-40:]:<40} {100 * success:>7.0f}% {steps:>7.1f} {means[0]:>22.1f} {means[1]:>18.1f} "
              f"{means[2]:>18.1f} {past_text:>12}")


if __name__ == "__main__":
    main()
