#!/usr/bin/python3
"""A straightforward NumPy GCC-PHAT over the same windows as bench_gcc's BM_GccPhatWindow.

Per window, as plugins/audio/gcc.cpp does it: Hann taper, np.fft.rfft of both channels, the PHAT-weighted
cross-power spectrum X0·conj(X1), np.fft.irfft zero-padded by the interpolation factor, the maximum
over |lag| <= d/c, a 3-point parabola, theta = arccos(c·tau/d). One window at a time, as a per-frame
estimator runs; `--batch` also times all windows in one 2-D call, for comparison.

  /usr/bin/python3 bench/gcc_phat_numpy.py /tmp/percept_bench_60min_stereo_16k_v2.wav --factor 1

Prints one JSON line. Needs Debian's python3-numpy (/usr/bin/python3); reads 16-bit WAV with `wave`.
"""
import argparse
import json
import sys
import time
import wave

try:
    import numpy as np
except ImportError:
    sys.exit("gcc_phat_numpy.py: NumPy is missing: apt-get install python3-numpy, and run it with /usr/bin/python3")

RATE, WINDOW, HOP = 16000, 1024, 512
MAX_LAG = 0.135 / 343.0 * RATE


def read_windows(path, count, first):
    with wave.open(path, "rb") as w:
        if w.getnchannels() != 2 or w.getsampwidth() != 2 or w.getframerate() != RATE:
            sys.exit(f"{path}: expected 16-bit stereo at {RATE} Hz")
        frames = (count - 1) * HOP + WINDOW
        w.setpos(first)
        data = np.frombuffer(w.readframes(frames), dtype="<i2").astype(np.float32) / 32768.0
    data = data.reshape(-1, 2)
    starts = np.arange(count) * HOP
    idx = starts[:, None] + np.arange(WINDOW)[None, :]
    return np.ascontiguousarray(data[idx, 0]), np.ascontiguousarray(data[idx, 1])  # (count, WINDOW) each


def gcc_phat(x0, x1, taper, factor, reach):
    X0 = np.fft.rfft(x0 * taper)
    X1 = np.fft.rfft(x1 * taper)
    cross = X0 * np.conj(X1)
    cross /= np.abs(cross) + 1e-20
    r = np.fft.irfft(cross, n=WINDOW * factor)
    around = np.concatenate((r[-reach:], r[: reach + 1]))  # lags -reach .. reach
    best = int(np.argmax(around))
    offset = 0.0
    if 0 < best < 2 * reach:
        left, centre, right = around[best - 1], around[best], around[best + 1]
        denominator = left - 2 * centre + right
        if denominator < 0:
            offset = min(max(0.5 * (left - right) / denominator, -0.5), 0.5)
    lag = (best - reach + offset) / factor
    theta = np.arccos(np.clip(343.0 * lag / RATE / 0.135, -1.0, 1.0))
    return lag, theta


def gcc_phat_batch(x0, x1, taper, factor, reach):
    X0 = np.fft.rfft(x0 * taper, axis=1)
    X1 = np.fft.rfft(x1 * taper, axis=1)
    cross = X0 * np.conj(X1)
    cross /= np.abs(cross) + 1e-20
    r = np.fft.irfft(cross, n=WINDOW * factor, axis=1)
    around = np.concatenate((r[:, -reach:], r[:, : reach + 1]), axis=1)
    return (np.argmax(around, axis=1) - reach) / factor


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("wav")
    p.add_argument("--factor", type=int, default=1)
    p.add_argument("--windows", type=int, default=64)
    p.add_argument("--first", type=int, default=RATE, help="first sample of the first window (bench_gcc: 1 s)")
    p.add_argument("--repeats", type=int, default=50)
    p.add_argument("--batch", action="store_true")
    a = p.parse_args()
    x0, x1 = read_windows(a.wav, a.windows, a.first)
    n = np.arange(WINDOW)
    taper = (0.5 - 0.5 * np.cos(2 * np.pi * n / WINDOW)).astype(np.float32)
    reach = int(np.floor(MAX_LAG * a.factor))
    # CPU time, as Google Benchmark reports it, so that the ratio holds on a machine others share;
    # wall time beside it. The best of `repeats` passes over the windows.
    cpu = wall = float("inf")
    lags = []
    for _ in range(a.repeats):
        lags = []
        start_cpu, start_wall = time.process_time(), time.perf_counter()
        for k in range(a.windows):
            lags.append(gcc_phat(x0[k], x1[k], taper, a.factor, reach)[0])
        cpu = min(cpu, time.process_time() - start_cpu)
        wall = min(wall, time.perf_counter() - start_wall)
    out = {
        "implementation": "numpy " + np.__version__,
        "factor": a.factor,
        "windows": a.windows,
        "us_per_window": cpu / a.windows * 1e6,
        "windows_per_s": a.windows / cpu,
        "wall_us_per_window": wall / a.windows * 1e6,
        "mean_lag": float(np.mean(lags)),
    }
    if a.batch:
        batch = float("inf")
        for _ in range(a.repeats):
            start = time.process_time()
            gcc_phat_batch(x0, x1, taper, a.factor, reach)
            batch = min(batch, time.process_time() - start)
        out["batch_us_per_window"] = batch / a.windows * 1e6
    print(json.dumps(out))


if __name__ == "__main__":
    main()
