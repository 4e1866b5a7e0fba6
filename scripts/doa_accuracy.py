#!/usr/bin/env python3
"""Accuracy of the acoustic DoA branch over a simulated audio data set (issue: reverberant table).

Runs pipelines/audio_doa.yaml (per-frame histograms, PHAT and plain cross-correlation, and block
accumulation) on every recording of the chosen splits with the `percept` CLI, then scores each
(T60, SNR) cell against the recordings' truth.csv, as conventions.md "Metrics" defines:
  - per-window median absolute error (degrees) over the windows the voice gate passed whose centre
    falls while the speaker talks (the block variant has one estimate per gated second);
  - per-second bin accuracy (and within ±1 bin) over the seconds in which the speaker talks in at least
    half of the truth rows; a second without evidence is a miss.
Angles 35°–145° and the near-axis angles (5°–25°, 155°–175°) are scored separately.

  scripts/doa_accuracy.py DATASET [DATASET ...] [--splits test] [--markdown docs/results.md] [--check]

--markdown replaces the section between the doa-table markers of that file (creating it if needed).
--check asserts the CI floor the issue states and exits 1 with the failing cells.
Only the Python standard library is used.
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VARIANTS = {  # label -> --variant argument ('' = the pipeline's default: PHAT, per-frame histogram)
    "phat": "",
    "plain_cc": "none",
    "block_phat": "block",
}
BEGIN, END = "<!-- doa-table begin -->", "<!-- doa-table end -->"


def bin_of(deg, bins=18, lo=0.0, hi=180.0):
    if deg < lo or deg > hi:
        return -1
    return min(int((deg - lo) / (hi - lo) * bins), bins - 1)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def truth_rows(recording):
    rows = []
    for r in read_csv(recording / "truth.csv"):
        if r["speaker_azimuth_head_deg"] == "":
            continue
        rows.append((float(r["t"]), float(r["speaker_azimuth_head_deg"]), r["speaking"] == "1"))
    if any(b[0] < a[0] for a, b in zip(rows, rows[1:])):
        raise SystemExit(f"{recording / 'truth.csv'}: timestamps out of order")
    return rows


def speaking_at(truth, t):
    # The truth row nearest to t (30 Hz rows).
    best = min(truth, key=lambda r: abs(r[0] - t))
    return best[2], best[1]


def score_run(run_dir, truth, window_s):
    errors = []
    passed = {r["t"] for r in read_csv(run_dir / "voice.csv") if r["value"] == "1"}
    for r in read_csv(run_dir / "estimates.csv"):
        t = float(r["t"])
        # Per-frame estimates are stamped at their first sample; block estimates at the end of their second.
        if window_s > 0 and r["t"] not in passed:
            continue
        centre = t + window_s / 2 if window_s > 0 else t - 0.5
        talking, azimuth = speaking_at(truth, centre)
        if talking:
            errors.append(abs(float(r["azimuth_head_deg"]) - azimuth))
    seconds = hits = near = 0
    for r in read_csv(run_dir / "histograms.csv"):
        end = float(r["t"])
        period = [row for row in truth if end - 1.0 <= row[0] < end]
        if not period or 2 * sum(1 for row in period if row[2]) < len(period):
            continue
        seconds += 1
        if r["has_evidence"] != "1":
            continue
        p = [float(r[f"bin_{i}"]) for i in range(18)]
        estimate = max(range(18), key=lambda i: p[i])
        true_bin = bin_of(statistics.median(row[1] for row in period))
        hits += estimate == true_bin
        near += abs(estimate - true_bin) <= 1
    return errors, seconds, hits, near


def run_one(args):
    percept, recording, label, out = args
    cmd = [str(percept), "run", str(ROOT / "pipelines/audio_doa.yaml"), "--set", f"input={recording}", "--out", str(out), "--quiet"]
    if VARIANTS[label]:
        cmd += ["--variant", VARIANTS[label]]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr}")
    conditions = json.loads((recording / "conditions.json").read_text())
    truth = truth_rows(recording)
    window_s = 0.0 if label.startswith("block") else 1024 / conditions["sample_rate"]
    return (label, conditions["t60_s"], conditions["snr_db"], conditions["speaker"]["azimuth_head_deg"]), score_run(out, truth, window_s)


def group(azimuth):
    return "35-145" if 35 <= azimuth <= 145 else "axis"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("datasets", type=Path, nargs="+", help="data set folders (their recordings are pooled)")
    ap.add_argument("--splits", default="test", help="comma-separated splits to score (default test)")
    ap.add_argument("--percept", type=Path, default=ROOT / "build/bin/percept")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--markdown", type=Path, help="write the table into this file between the doa-table markers")
    ap.add_argument("--check", action="store_true", help="assert the CI floor (exit 1 when it is missed)")
    a = ap.parse_args()

    recordings = sorted(p for d in a.datasets for s in a.splits.split(",") if (d / s).is_dir() for p in (d / s).iterdir() if (p / "truth.csv").exists())
    if not recordings:
        raise SystemExit(f"{' '.join(map(str, a.datasets))}: no recordings in {a.splits}")
    with tempfile.TemporaryDirectory(prefix="percept_doa_") as tmp:
        jobs = [(a.percept, r, label, Path(tmp) / label / str(i)) for i, r in enumerate(recordings) for label in VARIANTS]
        with ThreadPoolExecutor(a.jobs) as pool:
            results = list(pool.map(run_one, jobs))

    cells = {}
    for (label, t60, snr, azimuth), (errors, seconds, hits, near) in results:
        c = cells.setdefault((label, t60, snr, group(azimuth)), {"errors": [], "seconds": 0, "hits": 0, "near": 0})
        c["errors"] += errors
        c["seconds"] += seconds
        c["hits"] += hits
        c["near"] += near

    def stats(label, t60, snr, grp):
        c = cells.get((label, t60, snr, grp))
        if not c or not c["seconds"]:
            return None
        return statistics.median(c["errors"]) if c["errors"] else float("nan"), c["hits"] / c["seconds"], c["near"] / c["seconds"], c["seconds"]

    t60s = sorted({k[1] for k in cells})
    snrs = sorted({k[2] for k in cells}, reverse=True)
    lines = [BEGIN, "",
             f"`scripts/doa_accuracy.py DATASET --splits {a.splits} --markdown docs/results.md` on {len(recordings)} recordings "
             f"({', '.join(d.name for d in a.datasets)}). Each cell: median per-window error (°) / per-second bin accuracy / within ±1 bin "
             "(seconds scored).", ""]
    for grp, title in (("35-145", "Source angles 35°–145°"), ("axis", "Near the axis (5°–25°, 155°–175°)")):
        lines += [f"**{title}**", "", "| T60 (s) | SNR (dB) | " + " | ".join(VARIANTS) + " |", "|---|---|" + "---|" * len(VARIANTS)]
        for t60 in t60s:
            for snr in snrs:
                row = []
                for label in VARIANTS:
                    s = stats(label, t60, snr, grp)
                    row.append("–" if s is None else f"{s[0]:.1f} / {s[1]:.2f} / {s[2]:.2f} ({s[3]})")
                lines.append(f"| {t60:g} | {snr:g} | " + " | ".join(row) + " |")
        lines.append("")
    lines.append(END)
    table = "\n".join(lines)
    print(table)

    if a.markdown:
        text = a.markdown.read_text() if a.markdown.exists() else "# Results\n\n"
        if BEGIN in text and END in text:
            text = text[: text.index(BEGIN)] + table + text[text.index(END) + len(END):]
        else:
            text = text.rstrip("\n") + "\n\n## Acoustic direction of arrival over the simulated audio data set\n\n" + table + "\n"
        a.markdown.write_text(text)

    if a.check:
        failures = []
        s = stats("phat", 0.2, 20, "35-145")
        if s is None or s[1] < 0.9:
            failures.append(f"T60 0.2 s / 20 dB, 35°-145°: per-second bin accuracy {None if s is None else round(s[1], 3)} < 0.9")
        for t60 in t60s:
            for snr in snrs:
                if t60 == 0 or snr < 10:
                    continue
                p, n = stats("phat", t60, snr, "35-145"), stats("plain_cc", t60, snr, "35-145")
                if p is None or n is None:
                    continue
                if not p[0] < n[0]:
                    failures.append(f"T60 {t60} s / {snr} dB: PHAT median error {p[0]:.2f}° is not below plain CC's {n[0]:.2f}°")
                if p[1] < n[1]:
                    failures.append(f"T60 {t60} s / {snr} dB: PHAT bin accuracy {p[1]:.2f} is below plain CC's {n[1]:.2f}")
        if failures:
            print("doa_accuracy: the CI floor is missed:\n  " + "\n  ".join(failures), file=sys.stderr)
            return 1
        print("doa_accuracy: the CI floor holds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
