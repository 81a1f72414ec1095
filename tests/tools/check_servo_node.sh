#!/usr/bin/env bash
# parallax_servo_node between a vision process and a ROS 2 subscriber, over DDS on loopback:
#   check_servo_node.sh BIN_DIR ROS2_PEER WORK_DIR TRUTH_PORT
# parallax_robot --write-params writes the lab scene's rig calibration and servo parameters
# (with its goal); the node runs 9 s on them; parallax_vision --transport dds renders the
# scene 4 s and publishes its features; ros2_peer (decoding the bytes with the .msg layout)
# reads the node's /parallax/twist twice: at ≈ 2.5 s, while features come (non-zero twists,
# stamped with the features' capture times: at most 3 distinct stamps in 50 samples of a
# 1 kHz twist from 30 Hz frames), and ≈ 1.5 s after vision has stopped (the watchdog:
# zero twists). CYCLONEDDS_URI and ROS_DOMAIN_ID come from the environment.
set -u
bin="$1"
peer="$2"
work="$3"
truth_port="$4"
rm -rf "$work"
mkdir -p "$work"
fail() {
  echo "FAIL: $*"
  for f in write node vision peer1 peer2; do [ -f "$work/$f.txt" ] && { echo "--- $f:"; cat "$work/$f.txt"; }; done
  exit 1
}
"$bin/parallax_robot" --write-params "$work" > "$work/write.txt" 2>&1 || fail "--write-params failed"
"$bin/parallax_servo_node" --params "$work/servo_node.yaml" --duration 9 > "$work/node.txt" 2>&1 &
node=$!
sleep 0.5
"$bin/parallax_vision" --transport dds --duration 4 --epoch-file "$work/epoch" \
  --truth-port "$truth_port" > "$work/vision.txt" 2>&1 &
vision=$!
sleep 2.5
"$peer" echo-twist /parallax/twist 50 > "$work/peer1.txt" 2>&1 || fail "the first subscriber failed"
wait "$vision" || fail "parallax_vision failed"
sleep 1.5  # the watchdog (0.25 s) has long stopped the twist
"$peer" echo-twist /parallax/twist 20 > "$work/peer2.txt" 2>&1 || fail "the second subscriber failed"
wait "$node" || fail "parallax_servo_node exit $?"

n=$(grep -c "^twist .* frame=parallax_sensor " "$work/peer1.txt")
[ "$n" -eq 50 ] || fail "the first subscriber decoded $n of 50 twists"
zero="linear=0.000000,0.000000,0.000000 angular=0.000000,0.000000,0.000000"
grep "^twist" "$work/peer1.txt" | grep -q -v "$zero" || fail "every twist was zero while features came"
stamps=$(grep -o "stamp=[0-9.]*" "$work/peer1.txt" | sort -u | wc -l)
[ "$stamps" -le 3 ] || fail "$stamps distinct stamps in 50 twists: not the features' capture times"
first=$(grep -o "stamp=[0-9]*" "$work/peer1.txt" | head -n 1 | cut -d= -f2)
now=$(date +%s)
[ $((now - first)) -le 10 ] && [ $((now - first)) -ge 0 ] || fail "stamp $first is not ROS time (now $now)"
m=$(grep "^twist" "$work/peer2.txt" | grep -c "$zero")
[ "$m" -eq 20 ] || fail "after vision stopped, $m of 20 twists were zero (the watchdog)"
accepted=$(grep -o "features accepted [0-9]*" "$work/node.txt" | awk '{print $3}')
[ "${accepted:-0}" -ge 90 ] || fail "the node accepted ${accepted:-0} features (vision sent ≈ 120)"
echo "servo node: $(grep -o '[0-9]* cycles.*' "$work/node.txt" | head -n 1)"
echo "  while features came: 50 twists, $stamps distinct capture stamps, e.g. $(grep '^twist' "$work/peer1.txt" | tail -n 1)"
echo "  after vision stopped: 20 of 20 twists zero (watchdog)"
echo "servo node: passed"
