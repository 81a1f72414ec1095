#!/usr/bin/env bash
# The thesis's two-PC system as three processes on loopback: parallax_rc8_sim (the
# controller), parallax_robot (the robot PC) and parallax_vision (the vision PC and the world),
# on the §5.6 moving-target grasp of apps/lab_scene.hpp, beside the in-process run of the
# same scene. One case per ctest, each stops by itself:
#   check_lab.sh BIN_DIR WORK_DIR PORT CASE [SEED]
#   grasp         the grasp, reported beside the in-process run; it must grasp
#   vision_killed vision killed at 5 s and started again at 7 s: the robot holds within its
#                 watchdog, resumes, and the run still ends
#   lossy         20 % loss, duplication and reordering on the feature link (parallax_relay):
#                 no older feature acted on, and the grasp
#   robot_sigint  SIGINT to parallax_robot mid-run: the controller's log shows the orderly shutdown
#   rc8_killed    the controller killed mid-run: the robot's b-CAP client times out (2 attempts of
#                 200 ms), stops, reports, exits 1
#   grasp_dds, vision_killed_dds
#                 the same with the features and joints as ROS 2 topics over DDS (--transport
#                 dds; CYCLONEDDS_URI and ROS_DOMAIN_ID from the environment): the same grasp,
#                 the same hold and resumption after rediscovery; where ROS2_PEER names
#                 tests/ros2_peer, a separate subscriber joining late must read the robot's
#                 /parallax/twist, decoded from the .msg layout, moving the arm
#   type_mismatch_dds
#                 no vision process; ROS2_PEER publishes TwistStamped on /parallax/features:
#                 the robot must say which type it met there and which it expects, and hold
#   replay        a grasp run that records both cameras (--record), then a new controller and
#                 robot fed from that recording (--source images:DIR): the first must grasp, the
#                 replay must send the same features at the same capture times (its grasp is
#                 reported: a recording cannot answer the arm's motion)
# ROBOT_RATE (environment, default 1000) is parallax_robot's control rate [Hz]; LAB_PARAMS a
# servo parameter file it takes (--params).
# PORT .. PORT+4 are used. The simulator tolerates 25 missed cycles (200 ms), not its default 3:
# on a loaded machine (CI) the robot process may be held up longer than 24 ms, and these cases
# are not about that (Rc8Sim.MissedCycles* is).
set -u
bin="$1"
case="$4"
work="$2/$case"
port="$3"
seed="${5:-1}"
rm -rf "$work"
mkdir -p "$work"
source "$(dirname "$0")/rc8_log.sh"
rc8_port=$port feature_port=$((port + 1)) joint_port=$((port + 2)) truth_port=$((port + 3)) relay_port=$((port + 4))
epoch="$work/epoch"
log="$work/rc8.log"
fail() {
  echo "FAIL ($case): $*"
  for f in rc8 robot vision vision2 relay; do [ -f "$work/$f.txt" ] && { echo "--- $f:"; cat "$work/$f.txt"; }; done
  kill "${pids[@]}" 2> /dev/null
  exit 1
}
pids=()
start_rc8() {
  "$bin/parallax_rc8_sim" --port "$rc8_port" --log "$log" --missed-cycles 25 --duration 60 \
    --exit-on-service-stop > "$work/rc8.txt" 2>&1 &
  rc8=$!
  pids+=("$rc8")
  sleep 0.3
}
start_robot() {  # feature port to read, then options
  local fp="$1"
  shift
  "$bin/parallax_robot" --rc8-port "$rc8_port" --feature-port "$fp" --joint-port "$joint_port" \
    --truth-port "$truth_port" --seed "$seed" --epoch-file "$epoch" --rate "${ROBOT_RATE:-1000}" \
    --attempts 2 "$@" > "$work/robot.txt" 2>&1 &
  robot=$!
  pids+=("$robot")
  sleep 0.2
}
vision() {  # output file, then options
  local out="$1"
  shift
  "$bin/parallax_vision" --joint-port "$joint_port" --truth-port "$truth_port" --seed "$seed" \
    --epoch-file "$epoch" "$@" > "$work/$out" 2>&1
}
vision_bg() {  # the same in the background: the program's own pid in $vpid, for signals
  local out="$1"
  shift
  "$bin/parallax_vision" --joint-port "$joint_port" --truth-port "$truth_port" --seed "$seed" \
    --epoch-file "$epoch" "$@" > "$work/$out" 2>&1 &
  vpid=$!
  pids+=("$vpid")
}
line() { grep -o "$2.*" "$work/$1" | head -n 1; }
report() {
  "$bin/parallax_vision" --reference --seed "$seed" > "$work/reference.txt" 2>&1 || fail "the in-process run failed"
  echo "three processes (seed $seed): $(line vision.txt 'the measured joints put the sensor')"
  echo "  robot: $(line robot.txt 'tracking error after')"
  echo "  robot: $(line robot.txt 'control loop')"
  echo "in one process  (seed $seed): $(line reference.txt 'grasp error')"
  local a b
  a=$(grep -o "max [0-9.]* px, rms" "$work/robot.txt" | awk '{print $2}')
  b=$(grep -o "after 0.5 s [0-9.]* px" "$work/reference.txt" | awk '{print $4}')
  echo "max tracking error after 0.5 s: three processes $a px (at the 30 Hz frames), one process $b px (every 1 ms cycle); difference $(awk -v a="$a" -v b="$b" 'BEGIN {printf "%+.2f", a - b}') px"
}

# CASE_dds: the same case with the features and joints as ROS 2 topics over DDS.
transport=()
case "$case" in
  *_dds) transport=(--transport dds) ;;
esac
# LAB_PARAMS (environment): a servo parameter file for parallax_robot (--params)
robot_params=()
[ -n "${LAB_PARAMS:-}" ] && robot_params=(--params "$LAB_PARAMS")
case "${case%_dds}" in
  grasp)
    start_rc8
    if [ ${#transport[@]} -gt 0 ] && [ -n "${ROS2_PEER:-}" ]; then
      # a ROS 2 subscriber of the twist, built from the .msg only, joining late (world time
      # ≈ 3.5 s), when the servo moves the arm
      (sleep 4 && exec "$ROS2_PEER" echo-twist /parallax/twist 100) > "$work/peer.txt" 2>&1 &
      peer=$!
      pids+=("$peer")
    fi
    start_robot "$feature_port" "${transport[@]}" "${robot_params[@]}"
    vision vision.txt --feature-port "$feature_port" "${transport[@]}" || fail "parallax_vision failed"
    wait "$robot"
    rc=$?
    wait "$rc8"
    [ "$rc" -eq 0 ] || fail "parallax_robot exit $rc"
    grep -q ": grasped" "$work/vision.txt" || fail "the three-process run did not grasp"
    grep -q "older than the one before (must be 0)" "$work/robot.txt" && ! grep -q " [1-9][0-9]* older than" "$work/robot.txt" ||
      fail "an older feature was acted on"
    accepted=$(grep -o "features accepted [0-9]*" "$work/robot.txt" | awk '{print $3}')
    [ "${accepted:-0}" -gt 300 ] || fail "only ${accepted:-0} features accepted"
    if [ -n "${peer:-}" ]; then
      wait "$peer" || fail "the twist subscriber failed"
      n=$(grep -c "^twist .* frame=parallax_sensor " "$work/peer.txt")
      [ "$n" -eq 100 ] || fail "the twist subscriber decoded $n of 100 samples"
      grep "^twist" "$work/peer.txt" | grep -q -v "linear=0.000000,0.000000,0.000000 angular=0.000000,0.000000,0.000000" ||
        fail "every twist the subscriber read was zero (the servo did not move the arm)"
      echo "a separate subscriber read 100 TwistStamped on /parallax/twist: $(grep '^twist' "$work/peer.txt" | tail -n 1)"
    fi
    if [ ${#robot_params[@]} -gt 0 ]; then
      grep -q "parameters from $LAB_PARAMS" "$work/robot.txt" || fail "the parameter file was not used"
      echo "$(line robot.txt 'parameters from')"
    fi
    echo "features: $(line robot.txt 'features accepted')"
    report
    ;;
  type_mismatch)
    [ -n "${ROS2_PEER:-}" ] || fail "ROS2_PEER (tests/ros2_peer) is needed"
    "$ROS2_PEER" offer-twist /parallax/features 6 > "$work/peer.txt" 2>&1 &
    peer=$!
    pids+=("$peer")
    start_rc8
    start_robot "$feature_port" "${transport[@]}" --duration 3
    wait "$robot"
    rc=$?
    wait "$rc8"
    kill "$peer" 2> /dev/null
    [ "$rc" -eq 0 ] || fail "parallax_robot exit $rc"
    expect="links: rt/parallax/features (parallax_msgs/msg/StereoPixels): not matched, another type: a writer of geometry_msgs::msg::dds_::TwistStamped_"
    grep -qF "$expect" "$work/robot.txt" || fail "the robot did not name the type mismatch"
    grep -q "features accepted 0;" "$work/robot.txt" || fail "features were accepted from a writer of another type"
    echo "type mismatch: $(line robot.txt 'links: ')"
    ;;
  vision_killed)
    start_rc8
    start_robot "$feature_port" "${transport[@]}"
    vision_bg vision.txt --feature-port "$feature_port" "${transport[@]}"
    v=$vpid
    sleep 5.5  # world time ≈ 5 s (the world starts 0.5 s after the first process)
    kill -KILL "$v"
    wait "$v" 2> /dev/null
    sleep 2
    vision vision2.txt --feature-port "$feature_port" "${transport[@]}" ||
      fail "the restarted parallax_vision failed"
    wait "$robot"
    rc=$?
    wait "$rc8"
    [ "$rc" -eq 0 ] || fail "parallax_robot exit $rc"
    hold=$(grep -o "longest time to a hold [0-9]*" "$work/robot.txt" | awk '{print $NF}')
    [ -n "$hold" ] && [ "$hold" -gt 0 ] || fail "the robot never held still"
    [ "$hold" -le 400 ] || fail "the hold took $hold ms (bound 375 ms + one cycle)"
    grep -q "feature gaps 1, resumed 1" "$work/robot.txt" || fail "the robot did not resume exactly once"
    echo "vision killed: the robot stood still $hold ms after the last feature (bound 250 ms watchdog + 125 ms braking), resumed when vision came back"
    echo "  after the restart: $(line vision2.txt 'the measured joints put the sensor')"
    ;;
  lossy)
    start_rc8
    start_robot "$feature_port"
    "$bin/parallax_relay" --listen-port "$relay_port" --to-port "$feature_port" --loss 0.2 --duplicate 0.2 \
      --reorder 0.2 --seed "$seed" --duration 20 > "$work/relay.txt" 2>&1 &
    relay=$!
    pids+=("$relay")
    vision vision.txt --feature-port "$relay_port" || fail "parallax_vision failed"
    wait "$robot"
    rc=$?
    kill -INT "$relay"
    wait "$relay"
    wait "$rc8"
    [ "$rc" -eq 0 ] || fail "parallax_robot exit $rc"
    ! grep -q " [1-9][0-9]* older than" "$work/robot.txt" || fail "an older feature was acted on"
    grep -q ", 0 older than the one before" "$work/robot.txt" || fail "no count of older features"
    dup=$(grep -o "[0-9]* duplicate" "$work/robot.txt" | awk '{print $1}')
    reo=$(grep -o "[0-9]* reordered" "$work/robot.txt" | awk '{print $1}')
    [ "$dup" -gt 0 ] && [ "$reo" -gt 0 ] || fail "the relay's duplicates and reorders did not reach the robot"
    grep -q ": grasped" "$work/vision.txt" || fail "no grasp at 20 % loss, duplication and reordering"
    echo "lossy link: $(cat "$work/relay.txt" | sed 's/parallax_relay: //')"
    echo "  robot: $(line robot.txt 'features accepted')"
    echo "  $(line vision.txt 'the measured joints put the sensor')"
    ;;
  robot_sigint)
    start_rc8
    start_robot "$feature_port"
    vision_bg vision.txt --feature-port "$feature_port" --duration 20
    v=$vpid
    sleep 4
    kill -INT "$robot"
    wait "$robot"
    rc=$?
    kill -INT "$v" 2> /dev/null
    wait "$v"
    wait "$rc8"
    [ "$rc" -eq 130 ] || fail "parallax_robot after SIGINT exit $rc (want 130)"
    got=$(rc8_after_last_move "$log")
    [ "$got" = "$RC8_SHUTDOWN_ORDER" ] || fail "the controller's log after the last slvMove is not the orderly shutdown:
$got"
    echo "robot SIGINT: exit 130; the controller's log ends with slvChangeMode 0, Motor 0, GiveArm, Robot_Release, Controller_Disconnect, Service_Stop"
    ;;
  rc8_killed)
    start_rc8
    start_robot "$feature_port"
    vision_bg vision.txt --feature-port "$feature_port" --duration 20
    v=$vpid
    sleep 4
    kill -KILL "$rc8"
    t0=$(date +%s%N)
    wait "$robot"
    rc=$?
    t1=$(date +%s%N)
    kill -INT "$v" 2> /dev/null
    wait "$v"
    [ "$rc" -eq 1 ] || fail "parallax_robot exit $rc (want 1)"
    grep -q "stopped at Robot_Execute slvMove: no answer from the controller (timeout after 2 attempts)" "$work/robot.txt" ||
      fail "the timeout was not reported"
    ms=$(( (t1 - t0) / 1000000 ))
    # The slvMove's 2 x 200 ms, then 6 shutdown requests that time out too: 2.8 s in all.
    [ "$ms" -le 3500 ] || fail "the robot took $ms ms to stop"
    echo "rc8 killed: the robot reported the timeout and exited 1, $ms ms after the kill (bound 2 x 200 ms, then 6 x 2 x 200 ms of shutdown requests)"
    ;;
  replay)
    start_rc8
    start_robot "$feature_port"
    vision vision.txt --feature-port "$feature_port" --record "$work/recording" \
      --log-sent "$work/sent_rendered.csv" || fail "parallax_vision --record failed"
    wait "$robot"
    rc=$?
    wait "$rc8"
    [ "$rc" -eq 0 ] || fail "parallax_robot exit $rc (recording run)"
    grep -q ": grasped" "$work/vision.txt" || fail "the recording run did not grasp"
    frames=$(($(wc -l < "$work/recording/cam0/data.csv") - 1))
    [ "$frames" -gt 300 ] || fail "the recording has $frames frames"
    mv "$work/robot.txt" "$work/robot_recording.txt"
    rm -f "$epoch"  # a new world for the replay
    start_rc8
    start_robot "$feature_port"
    vision vision2.txt --feature-port "$feature_port" --source "images:$work/recording" \
      --log-sent "$work/sent_replayed.csv" || fail "parallax_vision --source images: failed"
    wait "$robot"
    rc=$?
    wait "$rc8"
    [ "$rc" -eq 0 ] || fail "parallax_robot exit $rc (replay)"
    grep -q "(0 left and 0 right frames unpaired" "$work/vision2.txt" || fail "frames went unpaired"
    # The replay sends what the renderer sent: the same pixels and flags, frame for frame, at the
    # same capture times (the recording's first frame at world time 0). The renderer holds its
    # last frame unsent when the run ends; the replay sends every recorded frame.
    a=$(tail -n +2 "$work/sent_rendered.csv")
    sent=$(echo "$a" | wc -l)
    [ "$sent" -ge $((frames - 1)) ] || fail "the rendered run sent $sent of $frames frames"
    b=$(tail -n +2 "$work/sent_replayed.csv" | head -n "$sent")
    [ "$(echo "$a" | cut -d, -f2-)" = "$(echo "$b" | cut -d, -f2-)" ] ||
      fail "the replayed features differ from the rendered ones"
    first=$(echo "$a" | head -n 1 | cut -d, -f1)
    [ "$(echo "$a" | awk -F, -v f="$first" '{printf "%.0f\n", $1 - f}')" = "$(echo "$b" | cut -d, -f1)" ] ||
      fail "the replayed capture times differ from the rendered ones"
    echo "rendered and recorded ($frames frame pairs): $(line vision.txt 'the measured joints put the sensor')"
    echo "replayed: $(line vision2.txt 'pairs sent')"
    echo "  the same $sent feature messages as the rendered run, at the same capture times"
    echo "  (open loop, for the report only) $(line vision2.txt 'the measured joints put the sensor')"
    ;;
  *)
    echo "unknown case $case"
    exit 2
    ;;
esac
echo "lab: $case passed"
