#!/usr/bin/env python3
"""Recomputes CA50-CA99 and SSE from a study's --dump files, independently of the C++ code,
and compares them with the run files (OUT/runs/<config>/map_NNN.csv).

Usage: check_metrics.py STUDY_OUT DUMP_DIR

The definitions are docs/study.md's: the X-th percentile with linear interpolation between
order statistics; a cell is above a threshold when strictly greater, except that a threshold
equal to the maximum of the map it was taken from (ties at the top) means "at least" (with the
truth's threshold for both maps, with each map's own for that map); CA = TP / (TP + FP + FN);
the threshold is the truth's percentile for both maps, or each map's own ("ca_threshold":
"own" in study.json).
CA must match to 1e-9 (absolute), SSE to 1e-9 relative (the run files keep 12 significant
digits, the dumps 17). Exits 1 on any mismatch or when nothing was compared.
"""
import csv
import json
import math
import os
import re
import sys

LEVELS = [50.0, 75.0, 90.0, 95.0, 99.0]


def percentile(sorted_values, p):
    rank = p / 100.0 * (len(sorted_values) - 1)
    lo = int(math.floor(rank))
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (rank - lo) * (sorted_values[hi] - sorted_values[lo])


def above(values, threshold, inclusive):
    if inclusive:
        return [v >= threshold for v in values]
    return [v > threshold for v in values]


def csi(truth, estimate, t_truth, t_estimate, estimate_inclusive):
    truly = above(truth, t_truth, t_truth >= max(truth))
    claimed = above(estimate, t_estimate, estimate_inclusive)
    tp = sum(1 for a, b in zip(truly, claimed) if a and b)
    fp = sum(1 for a, b in zip(truly, claimed) if b and not a)
    fn = sum(1 for a, b in zip(truly, claimed) if a and not b)
    return 1.0 if tp + fp + fn == 0 else tp / (tp + fp + fn)


def milestone_step(percent, total, agents):
    per_agent = total // agents
    wanted = (total * percent + 99) // 100
    step = (wanted + agents - 1) // agents
    return max(1, min(step, per_agent))


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    out, dump = sys.argv[1], sys.argv[2]
    with open(os.path.join(out, "study.json")) as f:
        fingerprint = json.load(f)["fingerprint"]
    total = fingerprint["steps"]
    own = fingerprint.get("ca_threshold", "truth") == "own"
    compared = 0
    failures = 0
    worst_ca = worst_sse = 0.0
    for config in sorted(os.listdir(dump)):
        agents = int(re.search(r"-n(\d+)-", config).group(1))
        for name in sorted(os.listdir(os.path.join(dump, config))):
            m = re.fullmatch(r"map_(\d+)_t(\d+)\.csv", name)
            if not m:
                continue
            index, percent = int(m.group(1)), int(m.group(2))
            truth, estimate = [], []
            with open(os.path.join(dump, config, name)) as f:
                for row in csv.DictReader(f):
                    truth.append(float(row["truth"]))
                    estimate.append(float(row["estimate"]))
            st, se = sorted(truth), sorted(estimate)
            ca = []
            for level in LEVELS:
                t_truth = percentile(st, level)
                if own:
                    t_estimate = percentile(se, level)
                    inclusive = t_estimate >= se[-1]
                else:
                    t_estimate = t_truth
                    inclusive = t_truth >= st[-1]
                ca.append(csi(truth, estimate, t_truth, t_estimate, inclusive))
            sse = sum((e - t) ** 2 for t, e in zip(truth, estimate))
            step = milestone_step(percent, total, agents)
            run_path = os.path.join(out, "runs", config, "map_%03d.csv" % index)
            with open(run_path) as f:
                rows = [r for r in csv.DictReader(f) if int(r["step"]) == step]
            if len(rows) != 1:
                print("FAIL: %s has no step %d" % (run_path, step))
                failures += 1
                continue
            row = rows[0]
            for level, value in zip(LEVELS, ca):
                d = abs(value - float(row["ca%d" % int(level)]))
                worst_ca = max(worst_ca, d)
                if d > 1e-9:
                    print("FAIL: %s step %d CA%d: recomputed %.12g, run file %s"
                          % (run_path, step, level, value, row["ca%d" % int(level)]))
                    failures += 1
            d = abs(sse - float(row["sse"])) / max(abs(sse), 1e-300)
            worst_sse = max(worst_sse, d)
            if d > 1e-9:
                print("FAIL: %s step %d SSE: recomputed %.12g, run file %s"
                      % (run_path, step, sse, row["sse"]))
                failures += 1
            compared += 1
    print("compared %d milestone maps; worst CA difference %.3g, worst SSE relative %.3g"
          % (compared, worst_ca, worst_sse))
    if compared == 0:
        print("FAIL: no dump files in " + dump)
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
