#!/usr/bin/env bash
# Tool manners of every example program, one ctest. Usage:
#   check_tool_manners.sh BIN_DIR WORK_DIR PORT
# For each program: --help prints usage to stdout and exits 0; --version prints
# "<program> (parallax X.Y.Z)" and exits 0; an unknown option says
# "unknown option --x" on stderr and exits 2; a bad value names the option; a stray argument
# is refused. Then: --out creates missing parents; SIGINT / SIGTERM to a long-running tool
# gives its summary and exit 130 / 143; a receiver that got no packet exits non-zero.
set -u
bin="$1"
work="$2"
port="$3"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
rm -rf "$work"
mkdir -p "$work"

programs=(parallax_predictors parallax_demo parallax_stream parallax_receive
          parallax_feature_loop parallax_pixels parallax_rc8_sim parallax_vision parallax_robot
          parallax_relay parallax_catch)
# Built only with its optional components (yaml-cpp, urdfdom).
[ -x "$bin/parallax_own_robot" ] && programs+=(parallax_own_robot)
[ -x "$bin/parallax_calibrate" ] && programs+=(parallax_calibrate)
for p in "${programs[@]}"; do
  exe="$bin/$p"
  [ -x "$exe" ] || { fail "$p not built at $exe"; continue; }
  "$exe" --help > "$work/out" 2> "$work/err"
  rc=$?
  [ "$rc" -eq 0 ] || fail "$p --help exit $rc (want 0)"
  grep -q "^usage: $p" "$work/out" || fail "$p --help: no usage line on stdout"
  [ -s "$work/err" ] && fail "$p --help wrote to stderr: $(head -c 200 "$work/err")"
  "$exe" --version > "$work/out" 2> "$work/err"
  rc=$?
  [ "$rc" -eq 0 ] || fail "$p --version exit $rc (want 0)"
  grep -qE "^$p \(parallax [0-9]+\.[0-9]+\.[0-9]+\)$" "$work/out" || fail "$p --version: $(cat "$work/out")"
  "$exe" --no-such-option > "$work/out" 2> "$work/err"
  rc=$?
  [ "$rc" -eq 2 ] || fail "$p --no-such-option exit $rc (want 2)"
  grep -q "unknown option --no-such-option" "$work/err" || fail "$p: unknown option not named: $(cat "$work/err")"
  "$exe" stray-argument > "$work/out" 2> "$work/err"
  rc=$?
  [ "$rc" -eq 2 ] || fail "$p stray-argument exit $rc (want 2)"
  grep -q "unexpected argument stray-argument" "$work/err" || fail "$p: stray argument not named"
done

# A bad value names the option and the accepted range.
"$bin/parallax_receive" --port 0 > /dev/null 2> "$work/err"
rc=$?
[ "$rc" -eq 2 ] || fail "parallax_receive --port 0 exit $rc (want 2)"
grep -q -- "--port 0: must be an integer in \[1, 65535\]" "$work/err" || fail "bad value message: $(cat "$work/err")"
"$bin/parallax_demo" --duration 1 > /dev/null 2> "$work/err"
grep -q -- "--duration 1: must be a number in (1, 60\] s" "$work/err" || fail "demo range message: $(cat "$work/err")"

# A servo parameter file parallax_robot cannot honour is refused before anything starts,
# naming the file and the key (where the build has the calibration-file component).
if "$bin/parallax_robot" --help 2>&1 | grep -q -- "--params"; then
  sed -e 's/kind: ekf_coordinated_turn/kind: none/' \
    -e '/^  \(measurement_sigma_px\|initial_variance_px2\|max_missing_frames\|linear_acceleration_px\|angular_acceleration\):/d' \
    "$(dirname "$0")/../../apps/data/lab_servo.yaml" > "$work/params.yaml"
  "$bin/parallax_robot" --params "$work/params.yaml" > /dev/null 2> "$work/err"
  rc=$?
  [ "$rc" -eq 1 ] || fail "parallax_robot --params (another filter) exit $rc (want 1)"
  grep -q "params.yaml: filter.kind: parallax_robot's servo runs ekf_coordinated_turn, the file says none" \
    "$work/err" || fail "--params filter message: $(cat "$work/err")"
  printf 'rig:\n  calibration: stereo.yml\n' >> "$work/params.yaml"
  "$bin/parallax_robot" --params "$work/params.yaml" > /dev/null 2> "$work/err"
  grep -q "params.yaml: rig: this program takes no rig section" "$work/err" ||
    fail "--params rig message: $(cat "$work/err")"
fi

# --out creates missing parents.
"$bin/parallax_predictors" --out "$work/a/b/c" > "$work/out" 2>&1 || fail "parallax_predictors --out a/b/c failed: $(tail -n 3 "$work/out")"
[ -f "$work/a/b/c/prediction_errors.csv" ] || fail "--out did not create its missing parents"

# A receiver that got nothing exits non-zero, with its summary.
"$bin/parallax_receive" --port "$port" --duration 0.3 > "$work/out" 2>&1
rc=$?
[ "$rc" -ne 0 ] || fail "parallax_receive with 0 packets exit 0 (want non-zero)"
grep -q "received 0 valid packets" "$work/out" || fail "parallax_receive: no summary without packets"

# SIGINT / SIGTERM: summary, then 128 + signal.
check_signal() {  # name signal want command...
  local name="$1" sig="$2" want="$3"
  shift 3
  "$@" > "$work/sig_out" 2>&1 &
  local pid=$!
  sleep 1.5
  kill "-$sig" "$pid"
  local t0=$SECONDS
  wait "$pid"
  local rc=$?
  [ "$rc" -eq "$want" ] || fail "$name after SIG$sig exit $rc (want $want): $(tail -n 3 "$work/sig_out")"
  grep -q "stopped by signal\|sent .* feature sets\|final max feature error\|requests, .* refused" "$work/sig_out" ||
    fail "$name printed no summary after SIG$sig: $(tail -n 3 "$work/sig_out")"
  [ $((SECONDS - t0)) -le 3 ] || fail "$name took more than 3 s to stop after SIG$sig"
}
check_signal parallax_receive INT 130 "$bin/parallax_receive" --port "$port" --duration 30
check_signal parallax_receive TERM 143 "$bin/parallax_receive" --port "$port" --duration 30
check_signal parallax_rc8_sim TERM 143 "$bin/parallax_rc8_sim" --port "$port"
check_signal parallax_stream INT 130 "$bin/parallax_stream" --port "$port" --duration 15
check_signal parallax_feature_loop INT 130 "$bin/parallax_feature_loop" --role vision \
  --feature-port "$port" --joint-port $((port + 1)) --duration 30

if [ "$failures" -eq 0 ]; then
  echo "tool manners: all checks passed for ${#programs[@]} programs"
  exit 0
fi
echo "tool manners: $failures check(s) failed"
exit 1
