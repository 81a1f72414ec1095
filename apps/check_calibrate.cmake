# Runs parallax_calibrate hand-eye on the noisy stations of tests/calib/opencv_hand_eye.py and
# compares the pose it writes with cv2.calibrateHandEye's Park-Martin solution of the same
# stations (to 1e-9, compared by python3). Then: no step, or no --poses, exits 2; stations that
# cannot determine the pose exit 1 naming why; --version answers.
# Usage: cmake -DEXE=... -DIN=<hand_eye_files> -DOUT=<dir> -DPY=<python3> -P check_calibrate.cmake
file(MAKE_DIRECTORY ${OUT})
function(run expect_rc)
  execute_process(COMMAND ${EXE} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "parallax_calibrate ${ARGN}: exit ${rc}, expected ${expect_rc}\n${out}\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
endfunction()
run(0 hand-eye --poses ${IN}/hand_eye_noisy.yaml --out ${OUT}/hand_eye.yaml)
if(NOT last_out MATCHES "12 stations, 66 motions" OR NOT last_out MATCHES "translation rms")
  message(FATAL_ERROR "unexpected output: ${last_out}")
endif()
message(STATUS "${last_out}")
execute_process(
  COMMAND ${PY} -c "
import re, sys
text = open(sys.argv[1]).read()
nums = lambda key: [float(v) for v in re.search(key + r': \\[([^\\]]*)\\]', text).group(1).split(',')]
ours = nums('rotation') + nums('translation')
park = [l.split() for l in open(sys.argv[2]) if l.startswith('park ')][0][1:]
d = max(abs(a - float(b)) for a, b in zip(ours, park))
print('max |ours - OpenCV Park| = %.2e' % d)
sys.exit(0 if d < 1e-9 else 1)
" ${OUT}/hand_eye.yaml ${IN}/hand_eye_noisy_opencv.txt
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the written pose is not OpenCV's: ${out} ${err}")
endif()
message(STATUS "${out}")
run(2 --poses ${IN}/hand_eye_noisy.yaml --out ${OUT}/x.yaml)
run(2 hand-eye --out ${OUT}/x.yaml)
# Three stations rotated about one axis only.
set(pose "{rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: [0, 0, 0.3]}")
set(rz "{rotation: [0, -1, 0, 1, 0, 0, 0, 0, 1], translation: [0.1, 0, 0.3]}")
set(rz2 "{rotation: [-1, 0, 0, 0, -1, 0, 0, 0, 1], translation: [0, 0.1, 0.3]}")
file(WRITE ${OUT}/one_axis.yaml "stations:\n  - {base_T_flange: ${pose}, sensor_T_target: ${pose}}\n  - {base_T_flange: ${rz}, sensor_T_target: ${rz}}\n  - {base_T_flange: ${rz2}, sensor_T_target: ${rz2}}\n")
run(1 hand-eye --poses ${OUT}/one_axis.yaml --out ${OUT}/x.yaml)
if(NOT last_err MATCHES "not observable")
  message(FATAL_ERROR "unexpected error: ${last_err}")
endif()
run(1 hand-eye --poses ${OUT}/missing.yaml --out ${OUT}/x.yaml)
if(NOT last_err MATCHES "missing.yaml: cannot open")
  message(FATAL_ERROR "unexpected error: ${last_err}")
endif()
run(0 --version)
if(NOT last_out MATCHES "parallax_calibrate \\(parallax [0-9]+\\.[0-9]+\\.[0-9]+\\)")
  message(FATAL_ERROR "unexpected --version: ${last_out}")
endif()
message(STATUS "parallax_calibrate: all checks passed")
