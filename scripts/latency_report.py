#!/usr/bin/env python3
"""Latency table of the rtmsk pipeline from output bags (/kinematics, /muscle_states).

usage: latency_report.py BAG                       one run (a replay's or a live run's bag)
       latency_report.py --run N R BAG [--run ...] a sweep: N SO workers, replay rate R
           [--csv DIR] [--plots DIR] [--live] [--deadline 0.5] [--skip S] [--wrench-latency S]

Every message keeps the sensor stamp in header.stamp and carries {name, wall time} events
(ik_in ik_out id_in id_wrench id_start id_out so_in so_start so_out). Per event interval this
prints the mean and the 95th percentile (from the empirical CDF of a 1000-bin histogram, as the
published study; scripts/latency_stats.py), end to end (ik_in -> so_out), the processing beyond
the two waits ((so_out - ik_in) - (id_wrench - id_in): without the filter delay and the wait for
the insoles), the share of frames delivered (solved /muscle_states frames of the sensor sets the
runs' /kinematics hold, their union over all runs of a sweep) and the share on time at the SO
deadline (STATUS_DEADLINE frames are published in sequence: counted, not timed). --live (a run
on the live simulators, whose stamps and events share the wall clock) adds sensor stamp ->
ik_in, id_in, id_wrench, so_out and the insole link (each /insole sample's instant, its stamp
less --wrench-latency, to its receipt in the bag). --csv writes latency.csv (one row per run and interval) and runs.csv (one row per
run); --plots ecdf_<rate>x.png (end to end per N) and stages_<rate>x.png (mean per interval and
N). Runs with Debian's /usr/bin/python3 (python3-rosbag; python3-matplotlib for --plots).
"""
import argparse
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import latency_stats as ls  # noqa: E402

try:
    import rosbag
except ImportError:  # pragma: no cover
    sys.exit("latency_report.py: the rosbag Python module is missing (apt install python3-rosbag; "
             "use /usr/bin/python3)")

SOLVED = (0, 1, 2)  # STATUS_CONVERGED, DEGRADED, INFEASIBLE: activations published
DEADLINE = 4
END = "end to end: ik_in -> so_out"
PROC = "processing beyond the waits"
SENSOR_END = "sensor stamp -> so_out"
INSOLE_LINK = "insole instant -> received"


class Run:
    def __init__(self, workers, rate, bag, wrench_latency=0.1):
        self.workers, self.rate, self.bag = workers, rate, bag
        self.wrench_latency = wrench_latency
        self.values = {}  # interval -> [s]
        self.order = []
        self.kinematics = set()  # sensor stamps of /kinematics (units of 0.1 ms)
        self.solved = set()
        self.published = self.deadline = self.dynamics = 0
        self.filter_delay = []

    def add(self, key, v):
        if key not in self.values:
            self.values[key] = []
            self.order.append(key)
        self.values[key].append(v)

    def read(self, skip, live):
        with rosbag.Bag(self.bag) as bag:
            if not bag.get_message_count():
                return self  # nothing came out of the chain (counted as 0 % delivered)
            start = bag.get_start_time()
            for topic, msg, t in bag.read_messages(
                    topics=["/kinematics", "/dynamics", "/muscle_states"]):
                if t.to_sec() - start < skip:
                    continue
                # 0.1 ms keys: runs compute the same grid instant a few ns apart
                stamp = round(msg.header.stamp.to_sec() * 1e4)
                if topic == "/kinematics":
                    self.kinematics.add(stamp)
                    self.filter_delay.append(msg.delay)
                    continue
                if topic == "/dynamics":
                    self.dynamics += 1
                    continue
                self.published += 1
                if msg.status == DEADLINE:
                    self.deadline += 1
                    continue
                if msg.status not in SOLVED:
                    continue
                self.solved.add(stamp)
                ev = {e.name: e.stamp.to_sec() for e in msg.events}
                for key, v in ls.intervals(ev).items():
                    self.add(key, v)
                if live and "so_out" in ev:
                    sensor = msg.header.stamp.to_sec()
                    self.add("sensor stamp -> ik_in", ev["ik_in"] - sensor)
                    self.add("sensor stamp -> id_in", ev["id_in"] - sensor)
                    self.add("sensor stamp -> id_wrench", ev["id_wrench"] - sensor)
                    self.add(SENSOR_END, ev["so_out"] - sensor)
            if live:
                self.read_insoles(bag, start + skip)
        return self

    def read_insoles(self, bag, start):
        """Insole link: each sample's instant (its stamp less the link floor the driver's clock
        adds, id_node's ~wrench_latency) -> its receipt by the recorder (the bag time, wall)."""
        for _, msg, t in bag.read_messages(topics=["/insole/left", "/insole/right"]):
            if t.to_sec() >= start:
                self.add(INSOLE_LINK, t.to_sec() - (msg.header.stamp.to_sec() - self.wrench_latency))

    def stats(self, key):
        return ls.summary(self.values.get(key, []))

    def on_time(self):
        return (self.published - self.deadline) / self.published if self.published else float("nan")


def ms(x):
    return "%7.2f" % (x * 1e3)


def print_rate_table(rate, runs, live):
    print("\nlive run (simulators, real time)" if live else "\nreplay at %gx real time" % rate)
    print("  per interval: mean / p95 in ms (p95 from the ECDF of a 1000-bin histogram)")
    header = "  %-36s" % "interval" + "".join("  %17s" % ("N=%d" % r.workers) for r in runs)
    print(header)
    keys = []
    for r in runs:
        keys += [k for k in r.order if k not in keys]
    for key in keys:
        cells = []
        for r in runs:
            s = r.stats(key)
            cells.append("  %17s" % ("%s / %s" % (ms(s["mean"]).strip(), ms(s["p95"]).strip())
                                     if s["n"] else "-"))
        print("  %-36s" % key + "".join(cells))
    if live:
        print("  %-36s" % "of which filter delay (stated)" +
              "".join("  %17s" % ms(ls.mean(r.filter_delay)).strip() for r in runs))


def print_cpu(runs):
    """CPU per frame of each process while rosbag play ran (bench --pipeline writes
    <run bag>_cpu.json with scripts/cpu_during_play.py; runs without one are left out)."""
    rows = []
    for r in runs:
        path = os.path.splitext(r.bag)[0] + "_cpu.json"
        if os.path.exists(path) and r.kinematics:
            with open(path) as f:
                rows.append((r, json.load(f)))
    if not rows:
        return
    names = []
    for _, c in rows:
        names += [n for n in sorted(c["cpu"]) if n not in names]
    print("\nCPU while the bag played: ms per frame (user + system; % of one core)")
    print("  %-8s %-6s" % ("workers", "rate") + "".join("  %18s" % n for n in names) +
          "  %18s" % "all (% of 2 cores)")
    for r, c in rows:
        n, wall = len(r.kinematics), max(c["wall"], 1e-9)
        cells = ["  %18s" % ("%.3f (%.0f %%)" % (1e3 * c["cpu"][k] / n, 100 * c["cpu"][k] / wall)
                             if k in c["cpu"] else "-") for k in names]
        total = sum(c["cpu"].values())
        print("  %-8d %-6g" % (r.workers, r.rate) + "".join(cells) +
              "  %18s" % ("%.3f (%.0f %%)" % (1e3 * total / n, 50 * total / wall)))


def print_counts(runs, expected):
    print("\nframes (expected: the sensor sets of all runs' /kinematics, %d)" % len(expected))
    print("  %-8s %-6s %10s %9s %9s %9s %10s %10s" % (
        "workers", "rate", "kinematics", "dynamics", "published", "deadline", "delivered",
        "on time"))
    for r in runs:
        print("  %-8d %-6g %10d %9d %9d %9d %9.1f%% %9.1f%%" % (
            r.workers, r.rate, len(r.kinematics), r.dynamics, r.published, r.deadline,
            100 * ls.delivered_share(r.solved, expected), 100 * r.on_time()))


def print_targets(runs, expected, live):
    print("\ntargets")
    for r in runs:
        s = r.stats(PROC)
        share = ls.delivered_share(r.solved, expected)
        if r.rate in (1, 5):
            print("  N=%-2d %gx: processing beyond the waits p95 %s ms (<= 5): %s" % (
                r.workers, r.rate, ms(s["p95"]).strip(),
                "PASS" if s["p95"] <= 0.005 else "FAIL"))
        if r.rate == 1:
            print("  N=%-2d 1x: delivered %.1f %% (100 %%): %s" % (
                r.workers, 100 * share, "PASS" if share >= 1.0 else "FAIL"))
        if r.rate == 5:
            print("  N=%-2d 5x: delivered %.1f %% (>= 99 %%): %s" % (
                r.workers, 100 * share, "PASS" if share >= 0.99 else "FAIL"))
        if live:
            e = r.stats(SENSOR_END)
            print("  N=%-2d live: sensor stamp -> so_out p95 %s ms (<= 150): %s" % (
                r.workers, ms(e["p95"]).strip(), "PASS" if e["p95"] <= 0.150 else "FAIL"))
    by_workers = {}
    for r in runs:
        by_workers.setdefault(r.workers, {})[r.rate] = ls.delivered_share(r.solved, expected)
    for w in sorted(by_workers):
        best = ls.highest_rate(by_workers[w])
        print("  N=%-2d highest replay rate with >= 99 %% delivered (of %s): %s" % (
            w, ", ".join("%gx" % x for x in sorted(by_workers[w])),
            "%gx" % best if best is not None else "none"))


def write_csv(out_dir, runs, expected):
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "latency.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["workers", "rate", "interval", "n", "mean_ms", "p95_ms"])
        for r in runs:
            for key in r.order:
                s = r.stats(key)
                w.writerow([r.workers, r.rate, key, s["n"], "%.4f" % (s["mean"] * 1e3),
                            "%.4f" % (s["p95"] * 1e3)])
    with open(os.path.join(out_dir, "runs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["workers", "rate", "bag", "kinematics", "dynamics", "published", "deadline",
                    "expected", "delivered_pct", "on_time_pct"])
        for r in runs:
            w.writerow([r.workers, r.rate, r.bag, len(r.kinematics), r.dynamics, r.published,
                        r.deadline, len(expected),
                        "%.2f" % (100 * ls.delivered_share(r.solved, expected)),
                        "%.2f" % (100 * r.on_time())])
    print("\nwrote %s/latency.csv and runs.csv" % out_dir)


def write_plots(out_dir, rates, live):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(out_dir, exist_ok=True)
    key = SENSOR_END if live else END
    mode = "live" if live else "replay"

    def finish(fig, ax, title, name):
        ax.set_title(title)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, name), dpi=100)
        plt.close(fig)

    for rate, runs in rates.items():
        fig, ax = plt.subplots(figsize=(6, 4))
        for r in runs:
            xs, fs = ls.ecdf_points([v * 1e3 for v in r.values.get(key, [])])
            ax.plot(xs, fs, label="N = %d" % r.workers)
        ax.axhline(0.95, color="grey", lw=0.5, ls="--")
        p99 = [ls.ecdf_percentile(r.values.get(key, []), 99) * 1e3 for r in runs
               if r.values.get(key)]
        if p99:
            ax.set_xlim(0, 1.5 * max(p99))  # the body of the curves; the tail is in the table
        ax.set_xlabel("%s (ms)" % key)
        ax.set_ylabel("empirical CDF (1000-bin histogram)")
        finish(fig, ax, "rtmsk pipeline, %s %gx" % (mode, rate), "ecdf_%gx.png" % rate)
        stages = []
        for r in runs:
            stages += [k for k in r.order if k not in stages and "->" in k and
                       not k.startswith(("end", "sensor"))]
        fig, ax = plt.subplots(figsize=(9, 4))
        width = 0.8 / len(runs)
        for i, r in enumerate(runs):
            ax.bar([j + i * width for j in range(len(stages))],
                   [ls.mean(r.values.get(k, [])) * 1e3 for k in stages], width,
                   label="N = %d" % r.workers)
        ax.set_xticks([j + 0.4 - width / 2 for j in range(len(stages))])
        ax.set_xticklabels(stages, rotation=30, ha="right", fontsize=8)
        ax.set_yscale("log")
        ax.set_ylabel("mean (ms)")
        finish(fig, ax, "per-stage latency, %s %gx" % (mode, rate), "stages_%gx.png" % rate)
    print("wrote %s/ecdf_*.png and stages_*.png" % out_dir)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bag", nargs="?")
    ap.add_argument("--run", nargs=3, action="append", metavar=("WORKERS", "RATE", "BAG"),
                    default=[])
    ap.add_argument("--csv")
    ap.add_argument("--plots")
    ap.add_argument("--live", action="store_true")
    ap.add_argument("--skip", type=float, default=0.0)
    ap.add_argument("--wrench-latency", type=float, default=0.1,
                    help="s, id_node's ~wrench_latency (--live: insole instant = stamp - it)")
    args = ap.parse_args()
    specs = [(int(w), float(r), b) for w, r, b in args.run]
    if args.bag:
        specs.append((0, 1.0, args.bag))
    if not specs:
        ap.error("a BAG or --run WORKERS RATE BAG")
    runs = [Run(w, r, b, args.wrench_latency).read(args.skip, args.live) for w, r, b in specs]
    expected = set()
    for r in runs:
        expected |= r.kinematics
    rates = {}
    for r in sorted(runs, key=lambda x: (x.rate, x.workers)):
        rates.setdefault(r.rate, []).append(r)
    for rate, rr in rates.items():
        print_rate_table(rate, rr, args.live)
    print_counts(runs, expected)
    print_cpu(runs)
    print_targets(runs, expected, args.live)
    if args.csv:
        write_csv(args.csv, runs, expected)
    if args.plots:
        write_plots(args.plots, rates, args.live)
    return 0 if any(r.published for r in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
