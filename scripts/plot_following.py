#!/usr/bin/python3
"""Plots speaker-following runs: where the head points and where the speaker is, over time.

    /usr/bin/python3 scripts/plot_following.py docs/speaker_following.png out/following_step out/following_walker ...

Each run folder's pointing.csv (pipelines/speaker_following.yaml) gives one panel: the head's
pointing direction in the body frame (90° + measured pan), the speaker's true body-frame azimuth,
the ±10° band around it, and the speaker's talking intervals shaded. Needs NumPy and Matplotlib
(Debian: python3-numpy, python3-matplotlib), which Debian installs for /usr/bin/python3.
"""
import csv
import os
import sys

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # say what to install instead of a traceback
    sys.exit(f"plot_following.py needs NumPy and Matplotlib ({e}); apt-get install python3-numpy python3-matplotlib")


def read_pointing(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")

    def column(name):
        return np.array([float(r[name]) if r[name] != "" else np.nan for r in rows])

    return {k: column(k) for k in ("t", "pointing_body_deg", "speaker_azimuth_body_deg", "speaking")}


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    out, runs = argv[1], argv[2:]
    fig, axes = plt.subplots(len(runs), 1, figsize=(10, 2.8 * len(runs)), squeeze=False)
    for ax, run in zip(axes[:, 0], runs):
        p = read_pointing(os.path.join(run, "pointing.csv"))
        t, truth = p["t"], p["speaker_azimuth_body_deg"]
        talking = p["speaking"] == 1
        ax.fill_between(t, 0, 180, where=talking, color="0.9", step="mid", label="speaker talking")
        ax.fill_between(t, truth - 10, truth + 10, color="tab:green", alpha=0.15, label="±10° of the speaker")
        ax.plot(t, truth, color="tab:green", lw=1.5, label="speaker (truth, body frame)")
        ax.plot(t, p["pointing_body_deg"], color="tab:red", lw=1.5, label="head pointing (90° + pan)")
        ax.set_xlim(t[0], t[-1])
        lo = np.nanmin(np.concatenate([truth, p["pointing_body_deg"]])) - 15
        hi = np.nanmax(np.concatenate([truth, p["pointing_body_deg"]])) + 15
        ax.set_ylim(max(0, lo), min(180, hi))
        ax.set_ylabel("azimuth (°)")
        ax.set_title(os.path.basename(os.path.normpath(run)), loc="left", fontsize=10)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    axes[0, 0].legend(loc="upper right", fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv)
