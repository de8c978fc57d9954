#!/usr/bin/env bash
# rviz (debian's) with assets/ros/pushtamp.rviz against the ros sim, under its own xvfb screen:
# a ros master on a free port, pushtamp-ros-sim (robot_description, tf, joint states, depth and its
# point cloud, the true scene), robot_state_publisher and rviz. passes only when rviz subscribed
# to every topic the config names, each but the bridge's markers has a publisher (the bridge is
# left out: it loads for half a minute on a busy machine, and ros_end_to_end runs it), no node
# died and a screenshot shows rviz drew the coloured point cloud.
#   rviz.sh SIM CONFIG.rviz X11_SCREENSHOT [SCREENSHOT.png]
set -uo pipefail
sim="$1"
config="$2"
grab="$3"
shot="${4:-}"
rsp=/usr/lib/robot_state_publisher/robot_state_publisher
for tool in rosmaster rostopic rviz xvfb-run python3 "$rsp"; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (ros-core, rviz, ros-robot-state-publisher, xvfb); run scripts/setup" >&2; exit 1; }
done
# an x screen of its own: the rest runs inside xvfb-run
if [ -z "${PUSHTAMP_RVIZ_XVFB:-}" ]; then
  PUSHTAMP_RVIZ_XVFB=1 exec xvfb-run -a -s '-screen 0 960x600x24' "$0" "$@"
fi
work="$(mktemp -d "${TMPDIR:-/tmp}/pushtamp_rviz.XXXXXX")"
# shellcheck source=tests/ros/ros_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/ros_env.sh"
# TERM first, and a moment to end, then KILL
cleanup() {
  for p in "${pids[@]}"; do kill -TERM -- "-$p" 2>/dev/null; done
  for _ in 1 2 3 4 5 6 7 8 9 10; do
    local left=0
    for p in "${pids[@]}"; do kill -0 -- "-$p" 2>/dev/null && left=1; done
    ((left)) || break
    sleep 0.3
  done
  for p in "${pids[@]}"; do kill -KILL -- "-$p" 2>/dev/null; done
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in sim rsp rviz master; do echo "---- $f.log (tail)" >&2; tail -n 20 "$work/$f.log" >&2; done
  echo "logs in $work" >&2
  exit 1
}
# the topics rviz shows: every "Topic:" and "Marker Topic:" of the config, and tf (the robot
# model and the tf display read it)
mapfile -t topics < <(sed -n 's/^ *\(Marker \)\{0,1\}Topic: *\(\/[^ ]*\) *$/\2/p' "$config" | sort -u)
((${#topics[@]} >= 3)) || fail "the config names ${#topics[@]} topics (expected the point cloud and two marker arrays)"
topics+=(/tf /tf_static)

# waits on the master over xml-rpc (one short python, not a rostopic per poll):
#   master_wait SECONDS param NAME | subscribed TOPIC...
master_wait() {
  python3 - "$ROS_MASTER_URI" "$@" <<'PY'
import socket, sys, time, xmlrpc.client
master, limit, what, names = xmlrpc.client.ServerProxy(sys.argv[1]), float(sys.argv[2]), sys.argv[3], sys.argv[4:]
end = time.time() + limit
while True:
    try:
        if what == "param":
            missing = [n for n in names if not master.hasParam("/rviz_test", n)[2]]
        else:
            _, _, (_, subs, _) = master.getSystemState("/rviz_test")
            by_topic = {t: nodes for t, nodes in subs}
            missing = [t for t in names if not any(n.startswith("/rviz") for n in by_topic.get(t, []))]
    except (OSError, socket.error):
        missing = ["the master"]
    if not missing:
        sys.exit(0)
    if time.time() > end:
        print("missing after", limit, "s:", " ".join(missing))
        sys.exit(1)
    time.sleep(0.2)
PY
}

t0=$SECONDS
# the master alone (roscore's roslaunch gives it 10 s to start, too few on a loaded machine; the
# /rosout aggregator roscore adds is not needed)
start master rosmaster --core -p "$port" -w 3
start sim "$sim"
# robot_state_publisher reads robot_description once, at its start: after the sim has set it
master_wait 90 param /robot_description || fail "the sim set no /robot_description"
echo "$((SECONDS - t0)) s: /robot_description set"
start rsp "$rsp"
start rviz rviz -d "$config"
# every topic subscribed by rviz, then each checked with rostopic info
master_wait 90 subscribed "${topics[@]}" || fail "rviz did not subscribe to every topic"
# one rostopic info per topic, side by side (each is a python start-up of a second or two)
info_pids=()
for i in "${!topics[@]}"; do
  rostopic info "${topics[$i]}" >"$work/info_$i" 2>&1 &
  info_pids+=("$!")
done
wait "${info_pids[@]}"
for i in "${!topics[@]}"; do
  t="${topics[$i]}"
  info="$(cat "$work/info_$i")"
  echo "$info" | sed -n '/^Subscribers:/,$p' | grep -q '^ \* /rviz' || fail "rostopic info $t lists no rviz subscriber: $info"
  pubs="$(echo "$info" | sed -n '/^Publishers:/,/^$/p' | grep '^ \* /' | sed 's/ (.*//; s/^ \* //' | tr '\n' ' ')"
  # the bridge's markers have no publisher here (the bridge is not started)
  [ -n "$pubs" ] || [ "$t" = /pushtamp/markers ] || fail "nothing publishes $t"
  echo "rviz subscribes to $t, published by: ${pubs:-(the bridge, not started)}"
done
echo "$((SECONDS - t0)) s: rviz subscribed to ${#topics[@]} topics"
for n in sim rsp rviz; do alive "$(eval echo "\$${n}_pid")" || fail "$n died"; done
# rviz draws at 10 Hz: a few frames after the first clouds the rainbow points are on the screen
out="${shot:-$work/rviz.png}"
ok=0
shot_end=$((SECONDS + 30))
while ((SECONDS < shot_end)); do
  sleep 0.5
  coloured="$("$grab" "$out" | python3 -c 'import json, sys; print(json.load(sys.stdin)["coloured"])')" || fail "no screenshot"
  python3 -c "import sys; sys.exit(0 if $coloured > 0.01 else 1)" && { ok=1; break; }
done
((ok)) || fail "rviz drew no point cloud: $coloured of the screen coloured (expected > 0.01), see $out"
echo "screenshot: $coloured of the screen coloured${shot:+ ($shot)}"
rm -rf "$work"
echo "PASS in $((SECONDS - t0)) s"
