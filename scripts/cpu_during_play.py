#!/usr/bin/env python3
"""CPU time of the chain's processes while a replay's `rosbag play` runs (bench --pipeline).

usage: cpu_during_play.py BAG OUT.json [--ros-home DIR] [--timeout S]

Waits for the rosbag play process of BAG (its command line names the bag), then samples
/proc/<pid>/stat of it and of the processing nodes and the recorder of this ROS_HOME (their
command lines carry __log:=ROS_HOME/log/...: another chain on the machine is not counted) until
play ends, and writes {process: CPU seconds (user + system)} and the wall time of the play into
OUT.json. bench --pipeline divides by the frames of the run (ms of CPU per frame).
"""
import argparse
import json
import os
import time

NAMES = ("ik_node", "id_node", "so_node", "bag_recorder")
TICK = os.sysconf("SC_CLK_TCK")


def snapshot(bag, ros_home):
    found = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
            with open("/proc/%s/stat" % pid) as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue  # ended meanwhile
        name = None
        if "/rosbag/play" in cmd and bag in cmd:
            name = "rosbag play"
        elif ros_home in cmd:
            name = next((n for n in NAMES if n in cmd.split(" ", 1)[0]), None)
        if name:
            found[(pid, name)] = (int(fields[11]) + int(fields[12])) / TICK
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bag")
    ap.add_argument("out")
    ap.add_argument("--ros-home", default=os.environ.get("ROS_HOME", os.path.expanduser("~/.ros")))
    ap.add_argument("--timeout", type=float, default=600)
    a = ap.parse_args()
    bag, ros_home = os.path.realpath(a.bag), a.ros_home.rstrip("/") + "/log/"
    playing = lambda s: any(n == "rosbag play" for _, n in s)  # noqa: E731
    start = time.time()
    first = snapshot(bag, ros_home)
    while not playing(first):
        if time.time() - start > a.timeout:
            return 1
        time.sleep(0.05)
        first = snapshot(bag, ros_home)
    t0 = time.time()
    last, t1 = first, t0
    while True:
        s = snapshot(bag, ros_home)
        if not playing(s):
            break
        last, t1 = s, time.time()
        time.sleep(0.1)
    cpu = {}
    for key, v in last.items():
        if key in first:  # the same process at both ends
            cpu[key[1]] = cpu.get(key[1], 0.0) + v - first[key]
    with open(a.out, "w") as f:
        json.dump({"wall": t1 - t0, "cpu": cpu}, f)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
