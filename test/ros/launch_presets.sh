#!/usr/bin/env bash
# full_chain.launch's latency options resolve to the params README "Latency" documents
# (roslaunch --dump-params, no node started): ik_filter:=low_delay = a local polynomial, window 21,
# degree 4, delay 5 over the default filter (the 6 Hz lowpass_smooth), filter_window /
# filter_delay over the preset;
# insole_burst_max / insole_latency_jitter (a fixed simulated insole link) and realtime_priority
# (the three processing nodes only) set nothing unless given. ctest launch_presets.
# usage: launch_presets.sh REPO_ROOT (with the workspace sourced)
set -eo pipefail
launch="$1/launch/full_chain.launch"
fail=0
dump() { roslaunch --dump-params "$launch" subject:=gait2354 "$@" 2>&1; }
# value PARAMS KEY: the value of /KEY in a dump ("" when absent)
value() { sed -n "s|^/$2: ||p" <<<"$1"; }
expect() {  # PARAMS KEY EXPECTED LABEL
  local got
  got="$(value "$1" "$2")"
  if [ "$got" != "$3" ]; then
    echo "FAIL $4: /$2 is '$got', expected '$3'"
    fail=1
  else
    echo "ok   $4: /$2 = '$got'"
  fi
}
base="$(dump)"
[ -n "$(value "$base" ik_node/filter_window)" ] || { echo "FAIL: no ik_node params in:"; echo "$base"; exit 1; }
low="$(dump ik_filter:=low_delay)"
expect "$low" ik_node/filter_window 21 "low_delay"
expect "$low" ik_node/filter_delay 5 "low_delay"
expect "$low" ik_node/filter_degree 4 "low_delay"
expect "$low" ik_node/filter local_polynomial "low_delay"
expect "$base" ik_node/filter lowpass_smooth "the default filter"
over="$(dump ik_filter:=low_delay filter_window:=15 filter_delay:=3)"
expect "$over" ik_node/filter_window 15 "filter_window over the preset"
expect "$over" ik_node/filter_delay 3 "filter_delay over the preset"
config() { sed -n "s|^$1: *\([0-9.]*\).*|\1|p" "$2/config/insole_sim.yaml"; }
expect "$base" insole_sim/burst_max "$(config burst_max "$1")" "default insole link (config)"
expect "$base" insole_sim/latency_jitter "$(config latency_jitter "$1")" "default insole link (config)"
fixed="$(dump insole_burst_max:=1 insole_latency_jitter:=0.0)"
expect "$fixed" insole_sim/burst_max 1 "fixed insole link"
expect "$fixed" insole_sim/latency_jitter 0.0 "fixed insole link"
expect "$fixed" insole_sim/latency 0.1 "fixed insole link keeps insole_latency"
for n in ik_node id_node so_node; do expect "$base" $n/realtime_priority "" "no priority by default"; done
rt="$(dump realtime_priority:=20)"
for n in ik_node id_node so_node; do expect "$rt" $n/realtime_priority 20 "realtime_priority:=20"; done
for n in insole_sim ximu3_sim insole_driver ximu3_driver; do
  expect "$rt" $n/realtime_priority "" "realtime_priority: processing nodes only"
done
exit $fail
