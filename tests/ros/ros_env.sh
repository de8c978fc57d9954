# what the ros test scripts share, sourced after they set $work: a ros master uri on a free port
# with logs under $work, and nodes started each in its own process group (so a cleanup that ends
# the groups in $pids ends each node and everything it started)
port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_HOSTNAME=127.0.0.1 ROS_HOME="$work" ROS_LOG_DIR="$work/log"
pids=()
# start NAME COMMAND...: its output in $work/NAME.log, its pid in ${NAME}_pid
start() {
  local name="$1"; shift
  setsid "$@" >"$work/$name.log" 2>&1 &
  pids+=("$!")
  eval "${name}_pid=$!"
}
alive() { kill -0 "$1" 2>/dev/null; }
