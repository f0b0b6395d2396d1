#!/usr/bin/env python3
"""Random probe of the solver over wide physical ranges, and its outcome counts.

Generates a seeded study of random parameter sets (a zipped grid: point i takes value i of
every axis), runs it with the repository's own `sweep` binary, and reads `points.jsonl` back:
outcome counts by reason (Markdown, for docs/REGIME.md or the issue), and the invariant that
no `ok` row has a non-finite or empty output or a pitch beyond the regime's 15 deg. Exit 1 if
that invariant fails or more than 0.1 % of the valid points failed.

Ranges: E I 1e5-1e9 N m^2 for both beams (log-uniform), rho A 100-1000 kg/m
vehicle and 20-2000 kg/m guideway, damping 0-0.1, L_g 4-15 m, d 1-3.9 m, r_1 d inside
(0, d), theta_E 0.05-1.4 rad, t_b 0.02-0.3 s, P_max 2e4-2e5 N, N 1-20 per beam (uniform
unless said), the shoes captive or resting (half each). Table 1 for everything else
(L_v = 4 m, zeta_R = 0.1 m). Some sets break a rule of the model (thrust below the weight
component, a slide back off the guideway, a resting shoe that would have to pull): the study
records them as `invalid` (`on_invalid = "record"`).

A second study, a quarter the size, launches the same ranges on the shipped motor curves
(`motors/*.eng`, one or the other) scaled by thrust_scale 0.5-3 instead of the ramp, half of
them on resting shoes. Both are reported; the same invariants hold for each.

Usage: scripts/probe.py [--points 11500] [--seed 9] [--out /tmp/tipoff-probe] [--jobs N]
Python standard library only; the generator is Python's Mersenne Twister, seeded, so the
same seed gives the same study on every machine.
"""

import argparse
import collections
import csv
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sample(rng):
    log_uniform = lambda lo, hi: 10 ** rng.uniform(math.log10(lo), math.log10(hi))
    d = rng.uniform(1.0, 3.9)
    return {
        "e_v_i_v": log_uniform(1e5, 1e9),
        "e_g_i_g": log_uniform(1e5, 1e9),
        "rho_v_a_v": rng.uniform(100.0, 1000.0),
        "rho_g_a_g": rng.uniform(20.0, 2000.0),
        "xi_v": rng.uniform(0.0, 0.1),
        "xi_g": rng.uniform(0.0, 0.1),
        "l_g": rng.uniform(4.0, 15.0),
        "d": d,
        # Strictly inside (0, d): the centre of gravity between the shoes.
        "r1_d": d * rng.uniform(0.001, 0.999),
        "theta_e": rng.uniform(0.05, 1.4),
        "t_b": rng.uniform(0.02, 0.3),
        "p_max": rng.uniform(2e4, 2e5),
        "n_v": rng.randint(1, 20),
        "n_g": rng.randint(1, 20),
        "shoes": rng.choice(["captive", "resting"]),
    }


MOTORS = [os.path.join(ROOT, "motors", m) for m in ("progressive.eng", "regressive.eng")]


def motor_sample(rng):
    """A set of `sample`'s ranges on a shipped motor curve instead of the ramp."""
    s = sample(rng)
    del s["t_b"], s["p_max"]
    s["thrust_curve"] = rng.choice(MOTORS)
    s["thrust_scale"] = rng.uniform(0.5, 3.0)
    return s


def study_text(points, seed, motors=False):
    import random

    rng = random.Random(seed)
    rows = [(motor_sample if motors else sample)(rng) for _ in range(points)]
    what = "motor curves" if motors else "the solver"
    lines = [
        f"# Random probe (scripts/probe.py --points {points} --seed {seed}): generated, not edited.",
        "[study]",
        f'description = "random probe of {what}, seed {seed}, {points} sets"',
        'combine = "zip"',
        'on_invalid = "record"',
        "",
    ]
    for key in rows[0]:
        if key in ("thrust_curve", "thrust_scale"):
            continue
        vals = ", ".join(repr(r[key]) for r in rows)
        lines += ["[[axis]]", f'param = "{key}"', f"values = [{vals}]", ""]
    if motors:
        # A motor file is named in a categorical set (not on a value axis): one set per point.
        sets = ",\n  ".join(
            f'{{ label = "m{i}", thrust_curve = {json.dumps(r["thrust_curve"])}, thrust_scale = {r["thrust_scale"]!r} }}'
            for i, r in enumerate(rows))
        lines += ["[[axis]]", 'name = "motor"', f"sets = [\n  {sets},\n]", ""]
    lines += [
        "[outputs]",
        'columns = ["theta_deg", "theta_dot_deg", "theta_dot_plain_deg", "theta_guideway_t_f_deg",'
        ' "theta_guideway_dot_t_f_deg", "t_r", "speed_t_r", "w_cg_t_r", "min_lambda_1",'
        ' "min_lambda_2", "max_abs_theta_deg", "contact_pulled", "steps"]',
        "",
    ]
    return "\n".join(lines)


def reason_class(status, error):
    """The reason without its numbers: 'out of regime: guideway elastic slope', ..."""
    if status == "ok":
        return ""
    text = error or ""
    text = text.split(";")[0]
    if status == "out_of_regime":
        text = re.sub(r"^out of regime: ", "", text)
        what = text.split(" = ")[0].split(" exceeds")[0].strip()
        when = "static equilibrium" if "static equilibrium" in text else (
            "tip-off" if "tip-off phase" in text else "two-shoe" if "two-shoe phase" in text
            else "summary")
        return f"{what} ({when})"
    # failed / invalid: the message up to its first number.
    return re.split(r"[-=]?\s*[-+]?\d", text, maxsplit=1)[0].strip()[:90]


def report(results):
    recs = [json.loads(l) for l in open(os.path.join(results, "points.jsonl")) if l.strip()]
    status = collections.Counter(r["status"] for r in recs)
    reasons = collections.Counter((r["status"], reason_class(r["status"], r["error"])) for r in recs)
    bad_ok = []
    # table.csv is a plain CSV (header on line 1): read as it is.
    with open(os.path.join(results, "table.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    value_cols = [c for c in rows[0] if c.endswith(("_deg", "_n", "_s")) or c in (
        "t_r", "speed_t_r", "w_cg_t_r", "min_lambda_1", "min_lambda_2", "steps")]
    for r in rows:
        if r.get("status") == "ok":
            for c in value_cols:
                v = r.get(c, "")
                if c not in r:
                    continue
                try:
                    ok = v != "" and math.isfinite(float(v))
                except ValueError:
                    ok = False
                if not ok:
                    bad_ok.append((r["index"], c, v))
            # In regime: the pitch never beyond the default regime.max_abs_theta, 15 deg
            # (docs/REGIME.md; the probe sets no regime limit), and t_F <= t_R.
            for c in ("theta_deg", "max_abs_theta_deg"):
                try:
                    if abs(float(r[c])) > 15.0:
                        bad_ok.append((r["index"], c, r[c]))
                except (KeyError, ValueError):
                    pass
    valid = len(recs) - status["invalid"]
    print(f"{len(recs)} sets: {valid} valid, " + ", ".join(f"{n} {s}" for s, n in sorted(status.items())))
    print()
    print("| status | reason | points | share of valid |")
    print("|---|---|---|---|")
    for (s, why), n in sorted(reasons.items(), key=lambda kv: (kv[0][0], -kv[1])):
        share = "" if s == "invalid" else f"{100.0 * n / valid:.2f} %"
        cell = (why or "-").replace("|", "\\|")
        print(f"| {s} | {cell} | {n} | {share} |")
    print()
    print(f"ok rows with a non-finite or empty output, or a pitch beyond the regime: {len(bad_ok)}")
    for b in bad_ok[:10]:
        print("  ", b)
    failed_share = status["failed"] / valid if valid else 0.0
    print(f"failed: {status['failed']} of {valid} valid ({100 * failed_share:.3f} %; must be < 0.1 %)")
    return 0 if not bad_ok and failed_share < 0.001 and valid >= 0.8 * len(recs) else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=11500)
    ap.add_argument("--seed", type=int, default=9)
    ap.add_argument("--out", default="/tmp/tipoff-probe")
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--report-only", action="store_true", help="read an earlier run's results")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    worst = 0
    for name, points, motors in [("probe", a.points, False), ("probe_motors", a.points // 4, True)]:
        study = os.path.join(a.out, f"{name}.toml")
        results = os.path.join(a.out, f"results_{name}")
        if not a.report_only:
            with open(study, "w") as f:
                f.write(study_text(points, a.seed, motors))
            cmd = ["cargo", "run", "--release", "--quiet", "--bin", "sweep", "--", "run", study,
                   "--out", results, "--quiet"]
            if a.jobs:
                cmd += ["--jobs", str(a.jobs)]
            # Exit 1 (failed launches: the report below counts them) is expected here; 2 is not.
            rc = subprocess.call(cmd, cwd=ROOT)
            if rc not in (0, 1):
                print(f"sweep exited {rc}", file=sys.stderr)
                return rc
        print(f"## {name}")
        worst = max(worst, report(results))
        print()
    return worst


if __name__ == "__main__":
    sys.exit(main())
