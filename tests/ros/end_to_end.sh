#!/usr/bin/env bash
# the real-robot path over real ros topics: roscore on a free port, pushtamp-ros-sim (bullet robot,
# rendered noisy depth) and pushtamp-ros (the bridge); faults injected on the way (camera_info
# missing, depth dropped, depth late, a joint_states gap). passes only when the sim reports every
# cube on the plate, the bridge logged each fault and retried, and neither node crashed.
#   end_to_end.sh BRIDGE SIM [TIMEOUT_S]
set -uo pipefail
bridge="$1"
sim="$2"
timeout_s="${3:-240}"
for tool in roscore rostopic python3; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found: ROS 1 (ros-core) is not installed; run scripts/setup" >&2; exit 1; }
done
work="$(mktemp -d "${TMPDIR:-/tmp}/pushtamp_ros_e2e.XXXXXX")"
# shellcheck source=tests/ros/ros_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/ros_env.sh"
cleanup() {
  for p in "${pids[@]}"; do kill -TERM -- "-$p" 2>/dev/null; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL -- "-$p" 2>/dev/null; done
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in bridge sim roscore; do echo "---- $f.log (tail)" >&2; tail -n 40 "$work/$f.log" >&2; done
  echo "logs in $work" >&2
  exit 1
}
wait_for() {  # wait_for SECONDS FILE PATTERN
  local end=$((SECONDS + $1))
  while ((SECONDS < end)); do
    grep -q -- "$3" "$2" 2>/dev/null && return 0
    sleep 0.3
  done
  return 1
}
pub() { rostopic pub -1 "$1" std_msgs/String "data: '$2'" >/dev/null 2>&1 || fail "rostopic pub $1 $2"; }

echo "roscore on port $port, logs in $work"
start roscore roscore -p "$port"
end=$((SECONDS + 30))
until rostopic list >/dev/null 2>&1; do ((SECONDS < end)) || fail "roscore did not come up"; sleep 0.5; done
start sim "$sim" --report "$work/report.json"
start bridge "$bridge"
wait_for 120 "$work/bridge.log" "ready" || fail "the bridge did not get ready"
wait_for 60 "$work/report.json" "blocks" || fail "the sim wrote no report"

# every fault in one message (rostopic pub takes seconds), timed by the sim: camera_info and
# depth stop for 14 s (camera_info goes stale after 5 s), then depth comes back stamped 2 s late
# for 5 s; joint_states pause for 1.5 s when the 2nd trajectory (the push) arrives; depth stops
# for 6 s when the 3rd (the way home after the push) arrives, so the observation after the push
# finds no image newer than the motion's end
pub /pushtamp_sim/fault "drop_camera_info 14; drop_depth 14; at 14 late_depth 5 2.0; after_trajectory 2 pause_joint_states 1.5; after_trajectory 3 drop_depth 6"
sleep 4
start_s=$SECONDS
rostopic pub -1 /pushtamp/request std_msgs/Empty "{}" >/dev/null 2>&1 || fail "no request sent"
wait_for 60 "$work/bridge.log" "camera_info missing" || fail "no log line for the missing camera_info"
wait_for 60 "$work/bridge.log" "late depth image" || fail "no log line for the late depth image"
wait_for 120 "$work/bridge.log" "joint_states gap" || fail "no log line for the joint_states gap"
wait_for 60 "$work/bridge.log" "dropped or late depth" || fail "no log line for the dropped depth image"
# the first trajectory only after the estimate from fresh depth
first_estimate=$(grep -n "estimated from depth" "$work/bridge.log" | head -1 | cut -d: -f1)
first_sent=$(grep -n "sent " "$work/bridge.log" | head -1 | cut -d: -f1)
[ -n "$first_estimate" ] && ((first_estimate < first_sent)) || fail "a trajectory was sent before any estimate"

wait_for "$timeout_s" "$work/bridge.log" "done: plan executed\|failed: " || fail "the bridge did not finish in $timeout_s s"
grep -q "failed: " "$work/bridge.log" && fail "the bridge failed"
alive "$sim_pid" || fail "the sim crashed"
alive "$bridge_pid" || fail "the bridge crashed"
# the released cubes settle
sleep 2
python3 - "$work/report.json" <<'PY' || fail "not every cube is on the plate"
import json, sys
r = json.load(open(sys.argv[1]))
print(f"sim: {r['on_plate']} of {r['blocks']} cubes on the plate, {r['trajectories']} trajectories")
for p in r.get("problems", []):
    print(f"sim: problem: {p}")
sys.exit(0 if r["succeeded"] and r["blocks"] > 0 else 1)
PY
grep -h "latency from the depth message\|estimated from depth" "$work/bridge.log" | head -3
echo "PASS in $((SECONDS - start_s)) s after the request"
