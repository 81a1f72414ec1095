#!/usr/bin/env bash
# parallax_servo_node between a vision process and a ROS 2 subscriber, over DDS on loopback:
#   check_servo_node.sh BIN_DIR ROS2_PEER WORK_DIR TRUTH_PORT [features|images|joints|apriltag]
# parallax_robot --write-params writes the lab scene's rig calibration and servo parameters
# (with its goal); the node runs 7 s on them; parallax_vision --transport dds renders the
# scene 3 s and publishes its features; ros2_peer (decoding the bytes with the .msg layout)
# reads the node's /parallax/twist twice: at ≈ 2 s, while features come (non-zero twists,
# stamped with the features' capture times: at most 3 distinct stamps in 50 samples of a
# 1 kHz twist from 30 Hz frames), and ≈ 1 s after vision has stopped (the watchdog: zero
# twists). CYCLONEDDS_URI and ROS_DOMAIN_ID come from the environment.
#
# images: the node reads the cameras' sensor_msgs/Image and CameraInfo that parallax_vision
# --publish-images publishes (a ROS 2 stereo camera driver's topics) and finds the markers
# itself; the same twist checks, and every frame it took must have the pixels and valid flags
# the vision process found in the same images (its --log-sent), to the logs' 1e-6 px; a
# subscriber decoding sensor_msgs/Image by its .msg layout reads the left images, and every
# twist's stamp must be one of theirs, to the nanosecond. A second node reads the same images
# with a rig calibration whose left cx is 8 px off the camera_info: it must refuse the left
# images naming the reason, take no frame and publish only zero twists. A third node reads
# two cameras of bad images (ROS2_PEER publish-image) whose camera_info agrees: a mono8 left
# image and a 640 × 480 right one; it must name both refusals and take no frame.
# joints: the closed loop through ROS 2 topics alone. ROS2_PEER velocity-controller plays a
# ros2_control arm (joint velocities in, decoded with the .msg layout; /joint_states out,
# integrated from the scene's start joints); the node reads features and joint states and
# commands joint velocities (servo_node_joints.yaml); parallax_vision renders the scene from
# /joint_states for its 15 s. The arm must grasp (vision's report), the node must have
# published commands the controller took, and none faster than the model's 1 rad/s. The
# controller stops 1.5 s before the node: the node must count at least 1000 cycles without a
# fresh joint state (its 0.1 s timeout), in which it commands zero.
# apriltag: the node finds AprilTags in mono8 images. ROS2_PEER publish-pgm-pair publishes a
# tag image drawn by tests/vision/apriltag_images.py (TAG_IMAGES, the fixture's directory) as
# the left camera and, 40 px shifted, as the right of a parallel rig; the node takes tag 3's
# corners as its four points. Every frame it took must have all four points in both images,
# within 0.25 px of the corners the drawing put there (left) and 40 px to their left (right).
# Exits 77 (skipped) without the drawings.
set -u
bin="$1"
peer="$2"
work="$3"
truth_port="$4"
mode="${5:-features}"
rm -rf "$work"
mkdir -p "$work"
fail() {
  echo "FAIL: $*"
  for f in write node vision peer1 peer2 wrong wrong_peer bad bad_left bad_right controller images; do [ -f "$work/$f.txt" ] && { echo "--- $f:"; cat "$work/$f.txt"; }; done
  exit 1
}
"$bin/parallax_robot" --write-params "$work" > "$work/write.txt" 2>&1 || fail "--write-params failed"
if [ "$mode" = apriltag ]; then
  tags="${TAG_IMAGES:-}/four_tags.pgm"
  truth="${TAG_IMAGES:-}/four_tags_truth.csv"
  if [ ! -f "$tags" ] || [ ! -f "$truth" ]; then
    echo "servo node: no tag drawings in '${TAG_IMAGES:-}' (python3-apriltag missing?): skipped"
    exit 77
  fi
  # a parallel rig of two 640 x 480 cameras 0.1 m apart (OpenCV's X_r = R X_l + T)
  k="[500, 0, 319.5, 0, 500, 239.5, 0, 0, 1]"
  awk -v k="$k" '
    /^image_width:/ { print "image_width: 640"; next }
    /^image_height:/ { print "image_height: 480"; next }
    /^(K1|K2|D1|D2|R|T):/ { m = $1 }
    /data:/ {
      sub(/data: .*/, "data: " (m ~ /K/ ? k : m ~ /D/ ? "[0, 0, 0, 0, 0]" : m == "R:" ? "[1, 0, 0, 0, 1, 0, 0, 0, 1]" : "[-0.1, 0, 0]"))
    }
    { print }' "$work/lab_stereo.yml" > "$work/tag_stereo.yml"
  # s*: tag 3's corners, left, and 40 px to their left, right
  goal=$(awk -F, '$1 == 3 && $2 != "c" { printf "    - [%s, %s, %s, %s]\n", $3, $4, $3 - 40, $4 }' "$truth")
  awk -v goal="$goal" '
    /^  calibration:/ { print "  calibration: tag_stereo.yml"; next }
    /^  target: markers/ { print "  target: apriltag\n  family: tag36h11\n  tags: 3"; next }
    /^  markers:/ || /^    - \[/ { next }
    /^  desired_px:/ { print; print goal; next }
    { print }' "$work/servo_node_images.yaml" > "$work/tag_node.yaml"
  "$bin/parallax_servo_node" --params "$work/tag_node.yaml" --duration 3.5 \
    --log-features "$work/taken.csv" > "$work/node.txt" 2>&1 &
  node=$!
  sleep 0.3
  "$peer" publish-pgm-pair /left/image_raw /left/camera_info /right/image_raw /right/camera_info \
    "$tags" 40 2.5 500 500 319.5 239.5 640 480 > "$work/camera.txt" 2>&1 || fail "the camera failed"
  wait "$node" || fail "parallax_servo_node exit $?"
  rows=$(($(wc -l < "$work/taken.csv") - 1))
  [ "$rows" -ge 30 ] || fail "the node took $rows frames (≈ 75 sent)"
  worst=$(awk -F, '
    NR == FNR { if ($1 == 3 && $2 != "c") { tu[$2] = $3; tv[$2] = $4 } next }
    FNR == 1 { next }
    {
      for (i = 0; i < 4; ++i) {
        c = 2 + 6 * i
        if ($(c + 4) != 1 || $(c + 5) != 1) { print "point " i " not found"; exit }
        e[1] = $c - tu[i]; e[2] = $(c + 1) - tv[i]; e[3] = $(c + 2) - (tu[i] - 40); e[4] = $(c + 3) - tv[i]
        for (j = 1; j <= 4; ++j) { d = e[j] < 0 ? -e[j] : e[j]; if (d > w) w = d }
      }
    }
    END { if (w != "") printf "%.3f\n", w }' "$truth" "$work/taken.csv")
  case "$worst" in
    point*) fail "in a frame the node took, $worst" ;;
  esac
  awk -v w="$worst" 'BEGIN { exit !(w != "" && w <= 0.25) }' ||
    fail "a corner the node took is $worst px from the drawn one"
  echo "servo node (apriltag): $(grep -o '[0-9]* cycles.*' "$work/node.txt" | head -n 1)"
  echo "  $rows frames of tag 3's corners from mono8 images, at most $worst px from the drawn corners"
  echo "servo node: passed"
  exit 0
fi
if [ "$mode" = joints ]; then
  # shellcheck disable=SC2046  # six numbers
  "$peer" velocity-controller /forward_velocity_controller/commands /joint_states 16.5 \
    $(cat "$work/start_joints.txt") > "$work/controller.txt" 2>&1 &
  controller=$!
  "$bin/parallax_servo_node" --params "$work/servo_node_joints.yaml" --duration 18 \
    > "$work/node.txt" 2>&1 &
  node=$!
  sleep 0.5
  "$bin/parallax_vision" --transport dds --epoch-file "$work/epoch" --truth-port "$truth_port" \
    > "$work/vision.txt" 2>&1 || fail "parallax_vision failed"
  wait "$node" || fail "parallax_servo_node exit $?"
  wait "$controller" || fail "the controller exit $?"
  grep -q "from the grasp pose: grasped" "$work/vision.txt" ||
    fail "the arm did not grasp: $(grep -o 'put the sensor .*' "$work/vision.txt")"
  taken=$(grep -o "[0-9]* commands taken, [0-9]* not zero" "$work/controller.txt")
  nonzero=$(echo "$taken" | awk '{print $4}')
  [ "${nonzero:-0}" -ge 1000 ] || fail "the controller took ${nonzero:-0} non-zero commands"
  fastest=$(grep -o "largest joint speed [0-9.]*" "$work/controller.txt" | awk '{print $4}')
  # the node scales its commands into the model's joint speed limit (1 rad/s each)
  awk -v f="$fastest" 'BEGIN { exit !(f > 0 && f <= 1.000001) }' ||
    fail "largest joint speed $fastest rad/s: not in (0, 1]"
  grep -q "joint states taken [1-9]" "$work/node.txt" || fail "the node took no joint state"
  # the controller stops 1.5 s before the node: 0.1 s later the node's commands stop
  stale=$(grep -o "([0-9]* without a fresh joint state" "$work/node.txt" | tr -d '(' | awk '{print $1}')
  [ "${stale:-0}" -ge 1000 ] || fail "${stale:-0} cycles without a fresh joint state (≈ 1400 expected)"
  echo "servo node (joints): $(grep -o 'joint states taken.*' "$work/node.txt")"
  echo "  controller: $taken, largest joint speed $fastest rad/s"
  echo "  $(grep -o 'at t = .*' "$work/vision.txt")"
  echo "servo node: passed"
  exit 0
fi
params="$work/servo_node.yaml"
vision_args=()
if [ "$mode" = images ]; then
  params="$work/servo_node_images.yaml"
  vision_args=(--publish-images --log-sent "$work/sent.csv")
  # a second node on the same images whose rig calibration has the left cx 8 px off (K1's cx,
  # the first 162.62803 of the file), publishing on topics of its own
  sed -e '0,/162\.62803/s//170.62803/' "$work/lab_stereo.yml" > "$work/wrong_stereo.yml"
  grep -q "170.62803" "$work/wrong_stereo.yml" || fail "could not edit the rig calibration"
  sed -e 's|calibration: lab_stereo.yml|calibration: wrong_stereo.yml|' \
    -e 's|twist: /parallax/twist|twist: /wrong/twist|' -e 's|status: /parallax/status|status: /wrong/status|' \
    "$params" > "$work/wrong_node.yaml"
  "$bin/parallax_servo_node" --params "$work/wrong_node.yaml" --duration 7 \
    --log-features "$work/wrong_taken.csv" > "$work/wrong.txt" 2>&1 &
  wrong=$!
  # a third node on two cameras of bad images whose camera_info agrees: a mono8 left image
  # (colour markers need colour) and a 640 × 480 right one (the rig's cameras are 320 × 240)
  sed -e 's|_image: /|_image: /bad/|' -e 's|_camera_info: /|_camera_info: /bad/|' \
    -e 's|twist: /parallax/twist|twist: /bad/twist|' -e 's|status: /parallax/status|status: /bad/status|' \
    "$params" > "$work/bad_node.yaml"
  # shellcheck disable=SC2046  # K1's fx, fy, cx, cy
  set -- $(grep -m1 -A4 "^K1:" "$work/lab_stereo.yml" | grep -o "data: .*" | tr -d '[],' |
    awk '{print $2, $6, $4, $7}')
  "$bin/parallax_servo_node" --params "$work/bad_node.yaml" --duration 7 \
    --log-features "$work/bad_taken.csv" > "$work/bad.txt" 2>&1 &
  bad=$!
  "$peer" publish-image /bad/left/image_raw /bad/left/camera_info mono8 320 240 4 "$1" "$2" "$3" \
    "$4" 320 240 > "$work/bad_left.txt" 2>&1 &
  "$peer" publish-image /bad/right/image_raw /bad/right/camera_info rgb8 640 480 4 "$1" "$2" "$3" \
    "$4" 320 240 > "$work/bad_right.txt" 2>&1 &
fi
"$bin/parallax_servo_node" --params "$params" --duration 7 --log-features "$work/taken.csv" \
  > "$work/node.txt" 2>&1 &
node=$!
sleep 0.5
"$bin/parallax_vision" --transport dds --duration 3 --epoch-file "$work/epoch" \
  --truth-port "$truth_port" "${vision_args[@]}" > "$work/vision.txt" 2>&1 &
vision=$!
if [ "$mode" = images ]; then
  # the left images' stamps around the first twists, as a ROS 2 subscriber sees them
  sleep 0.7
  "$peer" echo-image /left/image_raw 60 > "$work/images.txt" 2>&1 &
  images=$!
  sleep 1.3
else
  sleep 2
fi
"$peer" echo-twist /parallax/twist 50 > "$work/peer1.txt" 2>&1 || fail "the first subscriber failed"
if [ "$mode" = images ]; then
  "$peer" echo-twist /wrong/twist 50 > "$work/wrong_peer.txt" 2>&1 ||
    fail "the wrong node's subscriber failed"
fi
wait "$vision" || fail "parallax_vision failed"
sleep 1  # the watchdog (0.25 s) has long stopped the twist
"$peer" echo-twist /parallax/twist 20 > "$work/peer2.txt" 2>&1 || fail "the second subscriber failed"
wait "$node" || fail "parallax_servo_node exit $?"

zero="linear=0.000000,0.000000,0.000000 angular=0.000000,0.000000,0.000000"
n=$(grep -c "^twist .* frame=parallax_sensor " "$work/peer1.txt")
[ "$n" -eq 50 ] || fail "the first subscriber decoded $n of 50 twists"
grep "^twist" "$work/peer1.txt" | grep -q -v "$zero" || fail "every twist was zero while features came"
stamps=$(grep -o "stamp=[0-9.]*" "$work/peer1.txt" | sort -u | wc -l)
[ "$stamps" -le 3 ] || fail "$stamps distinct stamps in 50 twists: not the features' capture times"
first=$(grep -o "stamp=[0-9]*" "$work/peer1.txt" | head -n 1 | cut -d= -f2)
now=$(date +%s)
[ $((now - first)) -le 10 ] && [ $((now - first)) -ge 0 ] || fail "stamp $first is not ROS time (now $now)"
m=$(grep "^twist" "$work/peer2.txt" | grep -c "$zero")
[ "$m" -eq 20 ] || fail "after vision stopped, $m of 20 twists were zero (the watchdog)"
accepted=$(grep -o "\(features\|stereo frames\) accepted [0-9]*" "$work/node.txt" | awk '{print $NF}')
[ "${accepted:-0}" -ge 60 ] || fail "the node accepted ${accepted:-0} frames (vision sent ≈ 90)"
if [ "$mode" = images ]; then
  wait "$images" || fail "the image subscriber failed"
  grep -q "^image .* frame=left_camera size=320x240 encoding=rgb8 bigendian=0 step=960 data=230400$" \
    "$work/images.txt" || fail "the left image is not a 320x240 rgb8 sensor_msgs/Image"
  # every twist carries the stamp of the images it came from, to the nanosecond
  for st in $(grep -o "stamp=[0-9.]*" "$work/peer1.txt" | sort -u); do
    grep -q "^image $st " "$work/images.txt" || fail "twist $st is no left image's stamp"
  done
  # each frame the node took against the vision process's own detection of the same images:
  # matched by capture time (within 1 ms: the two processes convert to and from ROS time)
  same=$(awk -F, -v epoch="$(cat "$work/epoch")" '
    FNR == 1 { next }
    NR == FNR { t[FNR] = $1; row[FNR] = $0; n = FNR; next }
    {
      c = $1 - epoch; best = 0
      for (i = 2; i <= n; ++i) { d = t[i] - c; if (d < 0) d = -d; if (d < 1e6) best = i }
      if (best == 0) { print "unmatched " $1; exit }
      split(row[best], a, ",")
      for (k = 2; k <= 25; ++k) { d = a[k] - $k; if (d < 0) d = -d; if (d > 1.5e-6) { print "differs " $1 " column " k ": " a[k] " " $k; exit } }
      ++ok
    }
    END { print "same " ok + 0 }' "$work/sent.csv" "$work/taken.csv")
  case "$same" in
    same*) ;;
    *) fail "a frame the node took is not the vision process's: $same" ;;
  esac
  [ "${same#same }" -ge 60 ] || fail "only ${same#same } frames matched"
  # the node whose calibration disagrees with the camera_info
  wait "$wrong" || fail "the wrong node exit $?"
  grep -q "left camera_info refused: camera_info's K differs from the rig calibration's" \
    "$work/wrong.txt" || fail "the wrong node did not name the left camera_info's disagreement"
  grep -q "right camera_info refused" "$work/wrong.txt" && fail "its right camera_info was refused"
  m=$(grep "^twist" "$work/wrong_peer.txt" | grep -c "$zero")
  [ "$m" -eq 50 ] || fail "$m of 50 of the wrong node's twists zero with its left images refused"
  taken=$(($(wc -l < "$work/wrong_taken.csv") - 1))
  [ "$taken" -eq 0 ] || fail "the wrong node took $taken frames from refused images"
  left=$(grep -o "left: [0-9]* images before an agreeing camera_info" "$work/wrong.txt" | awk '{print $2}')
  [ "${left:-0}" -ge 60 ] || fail "the wrong node counted ${left:-0} left images refused (≈ 90 sent)"
  # the node of bad images
  wait "$bad" || fail "the bad images' node exit $?"
  grep -q "left image refused: mono8: colour markers need rgb8 or bgr8" "$work/bad.txt" ||
    fail "the node did not name the mono8 image's refusal"
  grep -q "right image refused: an image size other than the rig calibration's" "$work/bad.txt" ||
    fail "the node did not name the 640 x 480 image's refusal"
  grep -q "camera_info refused" "$work/bad.txt" && fail "an agreeing camera_info was refused"
  taken=$(($(wc -l < "$work/bad_taken.csv") - 1))
  [ "$taken" -eq 0 ] || fail "the bad images' node took $taken frames"
  bad_counts=$(grep -o "left: [0-9]* images before .*" "$work/bad.txt" | sed "s/; wake-up.*//")
fi
echo "servo node ($mode): $(grep -o '[0-9]* cycles.*' "$work/node.txt" | head -n 1)"
if [ "$mode" = images ]; then
  echo "  $same frames with the vision process's pixels and flags (to 1e-6 px); every twist stamp a left image's"
  echo "  the node with the left cx 8 px off: $(grep "camera_info refused" "$work/wrong.txt" | head -n 1)"
  echo "    $left left images refused, no frame taken, 50 of 50 twists zero"
  echo "  the node of bad images: $bad_counts"
fi
echo "  while features came: 50 twists, $stamps distinct capture stamps, e.g. $(grep '^twist' "$work/peer1.txt" | tail -n 1)"
echo "  after vision stopped: 20 of 20 twists zero (watchdog)"
echo "servo node: passed"
