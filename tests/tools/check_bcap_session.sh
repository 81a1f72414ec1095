#!/usr/bin/env bash
# parallax_stream's b-CAP session against parallax_rc8_sim, two processes on loopback.
# One case per ctest, each stops by itself:
#   check_bcap_session.sh BIN_DIR WORK_DIR PORT CASE
#   session   a whole session: exit 0, and the simulator's log shows the session in order
#   sigint    SIGINT to parallax_stream mid-stream: exit 130, the log shows the orderly shutdown
#   error     the controller answers an error HRESULT: the stream stops, names it, shuts down, exit 1
#   buf_full  an E_BUF_FULL burst: the same point again, every point still taken, exit 0
#   frozen    the controller stops answering: the client times out within its bound, exit 1
#   killed    the controller is killed: the same, and the stream reports no answer
#   tcp_session   the whole session over TCP (--transport tcp, --bcap-transport tcp)
#   tcp_killed    the TCP controller is killed mid-stream: the closed connection stops the
#                 stream at once (no timeout to wait out), exit 1
#   denso_python  a client written as DENSO's Python client behaves (TCP, lists as arrays,
#                 the default P format, then denso_robot_ros's 0x0124) against the simulator
# The simulator tolerates 25 missed cycles (200 ms) here, not its default 3: on a loaded CI
# machine the streamer may be held up longer than 24 ms, and these cases are not about that
# (Rc8Sim.MissedCycles* is).
set -u
bin="$1"
work="$2/$4"
port="$3"
case="$4"
rm -rf "$work"
mkdir -p "$work"
log="$work/rc8.log"
fail() { echo "FAIL ($case): $*"; echo "--- stream:"; cat "$work/stream.txt" 2>/dev/null; echo "--- rc8:"; cat "$work/rc8.txt" 2>/dev/null; echo "--- log tail:"; tail -n 12 "$log" 2>/dev/null; exit 1; }

start_rc8() {  # extra simulator options...
  "$bin/parallax_rc8_sim" --port "$port" --log "$log" --missed-cycles 25 --duration 30 \
    --exit-on-service-stop "$@" > "$work/rc8.txt" 2>&1 &
  rc8=$!
  sleep 0.3
}
stream() {  # extra stream options...
  "$bin/parallax_stream" --codec bcap --port "$port" --timeout-ms 100 --attempts 2 "$@" > "$work/stream.txt" 2>&1
}
source "$(dirname "$0")/rc8_log.sh"
check_shutdown() {  # the requests after the last slvMove must be the orderly shutdown
  got=$(rc8_after_last_move "$log")
  [ "$got" = "$RC8_SHUTDOWN_ORDER" ] || fail "the log after the last slvMove is not the orderly shutdown:
$got"
  grep -q "Service_Stop -> S_OK" "$log" || fail "Service_Stop was not accepted"
}

case "$case" in
  session)
    start_rc8
    stream --duration 1.5
    rc=$?
    wait "$rc8"
    [ "$rc" -eq 0 ] || fail "parallax_stream exit $rc (want 0)"
    want="Service_Start
Controller_Connect
Controller_GetRobot
Robot_Execute TakeArm
Robot_Execute Motor
Robot_Execute CurJnt
Robot_Execute slvRecvFormat
Robot_Execute slvChangeMode"
    got=$(rc8_calls "$log" | head -n 8)
    [ "$got" = "$want" ] || fail "the session did not open in order:
$got"
    moves=$(grep -c "slvMove -> S_OK\|slvMove -> S_BUF_FULL" "$log")
    [ "$moves" -ge 180 ] || fail "only $moves slvMove accepted in 1.5 s at 125 Hz"
    grep -q "refused" "$log" && fail "the simulator refused a request"
    check_shutdown
    grep -q "points accepted" "$work/stream.txt" || fail "no summary"
    echo "session: $moves points accepted; $(grep 'wake-up lateness' "$work/stream.txt")"
    ;;
  sigint)
    start_rc8
    # The program itself in the background, not the shell function: the signal must reach it.
    "$bin/parallax_stream" --codec bcap --port "$port" --timeout-ms 100 --attempts 2 --duration 10 \
      > "$work/stream.txt" 2>&1 &
    pid=$!
    sleep 1.5
    kill -INT "$pid"
    t0=$(date +%s%N)
    wait "$pid"
    rc=$?
    t1=$(date +%s%N)
    wait "$rc8"
    [ "$rc" -eq 130 ] || fail "parallax_stream after SIGINT exit $rc (want 130)"
    grep -q "orderly shutdown" "$work/stream.txt" || fail "no orderly-shutdown line"
    check_shutdown
    echo "sigint: stopped and shut down in $(( (t1 - t0) / 1000000 )) ms after SIGINT"
    ;;
  error)
    start_rc8 --error-after 100
    stream --duration 5
    rc=$?
    wait "$rc8"
    [ "$rc" -eq 1 ] || fail "parallax_stream exit $rc (want 1)"
    grep -q "stopped at Robot_Execute slvMove: E_SIM_INJECTED (0xA0000107)" "$work/stream.txt" ||
      fail "the HRESULT was not reported by name"
    [ "$(grep -c 'slvMove -> S_OK\|slvMove -> S_BUF_FULL' "$log")" -eq 100 ] || fail "not exactly 100 points taken"
    check_shutdown
    echo "error: stopped after 100 points on E_SIM_INJECTED, orderly shutdown in the log"
    ;;
  buf_full)
    start_rc8 --buf-full-after 50 --buf-full-count 5
    stream --duration 1.5
    rc=$?
    wait "$rc8"
    [ "$rc" -eq 0 ] || fail "parallax_stream exit $rc (want 0)"
    [ "$(grep -c 'slvMove -> E_BUF_FULL' "$log")" -ge 5 ] || fail "the burst did not reach the stream"
    grep -q " 0 busy" "$work/stream.txt" || fail "a point was given up"
    grep -q "refused" "$log" && grep -v E_BUF_FULL "$log" | grep -q refused && fail "a request other than E_BUF_FULL refused"
    check_shutdown
    echo "buf_full: $(grep -o '[0-9]* E_BUF_FULL answered with the same point' "$work/stream.txt"), no point lost"
    ;;
  frozen|killed)
    if [ "$case" = frozen ]; then start_rc8 --freeze-after 100; else start_rc8; fi
    t0=$(date +%s%N)
    stream --duration 10 &
    pid=$!
    if [ "$case" = killed ]; then
      sleep 1
      kill -KILL "$rc8"
    fi
    wait "$pid"
    rc=$?
    t1=$(date +%s%N)
    [ "$case" = frozen ] && kill "$rc8" 2> /dev/null
    wait "$rc8" 2> /dev/null
    [ "$rc" -eq 1 ] || fail "parallax_stream exit $rc (want 1)"
    grep -q "no answer from the controller (timeout after 2 attempts)" "$work/stream.txt" ||
      fail "the timeout was not reported"
    ms=$(( (t1 - t0) / 1000000 ))
    # 10 s of stream if nothing failed; the bound after the failure: 2 attempts x 100 ms for the
    # slvMove, then 6 shutdown requests that time out too (1.2 s).
    [ "$ms" -lt 6000 ] || fail "took $ms ms"
    echo "$case: the client timed out (2 x 100 ms), tried the shutdown and exited 1; run $ms ms in all"
    ;;
  tcp_session)
    start_rc8 --transport tcp
    stream --bcap-transport tcp --duration 1.5
    rc=$?
    wait "$rc8"
    [ "$rc" -eq 0 ] || fail "parallax_stream over TCP exit $rc (want 0)"
    grep -q "TCP connection accepted" "$log" || fail "no TCP connection in the log"
    grep -v "TCP connection" "$log" > "$work/calls.log"
    log="$work/calls.log"
    moves=$(grep -c "slvMove -> S_OK\|slvMove -> S_BUF_FULL" "$log")
    [ "$moves" -ge 180 ] || fail "only $moves slvMove accepted in 1.5 s at 125 Hz over TCP"
    grep -q "refused" "$log" && fail "the simulator refused a request"
    grep -q "reserved=0 Service_Start" "$log" || fail "the reserved word over TCP is not 0"
    check_shutdown
    echo "tcp_session: $moves points accepted over TCP; $(grep 'wake-up lateness' "$work/stream.txt")"
    ;;
  tcp_killed)
    start_rc8 --transport tcp
    t0=$(date +%s%N)
    stream --bcap-transport tcp --duration 10 &
    pid=$!
    sleep 1
    kill -KILL "$rc8"
    wait "$pid"
    rc=$?
    t1=$(date +%s%N)
    wait "$rc8" 2> /dev/null
    [ "$rc" -eq 1 ] || fail "parallax_stream exit $rc (want 1)"
    grep -q "stopped at Robot_Execute slvMove" "$work/stream.txt" || fail "the failed step was not named"
    ms=$(( (t1 - t0) / 1000000 ))
    [ "$ms" -lt 3000 ] || fail "took $ms ms"
    echo "tcp_killed: the closed connection stopped the stream; run $ms ms in all"
    ;;
  denso_python)
    py=/usr/bin/python3
    [ -x "$py" ] || py=python3
    start_rc8 --transport tcp
    "$py" "$(dirname "$0")/bcap_denso_style_client.py" 127.0.0.1 "$port" > "$work/stream.txt" 2>&1
    rc=$?
    wait "$rc8"
    [ "$rc" -eq 0 ] || fail "the DENSO-style client exit $rc"
    grep -q "denso-style client: passed" "$work/stream.txt" || fail "no pass line"
    grep -v "TCP connection" "$log" | grep -q "refused" && fail "the simulator refused a request"
    cat "$work/stream.txt"
    ;;
  *)
    echo "unknown case $case"
    exit 2
    ;;
esac
echo "bcap session: $case passed"
