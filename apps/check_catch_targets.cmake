# The catch targets this servo meets, asserted on 200 scenarios per stereo rig (seeds 1-200,
# target speeds 0-5 cm/s, 30 Hz, one frame of latency; the default configuration), from exact
# projections + noise, or with -DFROM_PIXELS=ON from rendered images (the targets' own feed).
# Measured at this size: 200/200 grasps per rig on both feeds; exact projections: tracking
# error median of the runs' p50 0.55 px, p95 over the runs' p95 3.7-3.8 px; from images:
# 0.061-0.062 px and 0.80-0.81 px, feature p95 3.83 px (parallel) and 3.84 px (verged)
# (docs/catching.md).
# - grasps >= 196/200: the threshold is 4 below the measured count. If the true rate were
#   99.5 %, 5 or more misses in 200 have probability 0.0036 (binomial), so the test fails
#   by chance that rarely; a servo change that costs 2 % of the grasps fails it.
# - tracking error median of p50 <= 2 px and p95 <= 5 px (the targets), with no miss
#   reported ok.
# - from images, the feature error target too: the 95th percentile over the runs of their
#   feature p95 <= 5 px. The bound is the target itself, not a margin below a measured value.
if(NOT DEFINED SCENARIOS)
  set(SCENARIOS 200)
endif()
if(NOT DEFINED MIN_GRASPED)
  set(MIN_GRASPED 196)
endif()
set(feed "")
if(FROM_PIXELS)
  set(feed --from-pixels)
endif()
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} --scenarios ${SCENARIOS} --speed-max 0.05 --sensors parallel,verged
                        ${feed} --jobs 2 --out ${OUT} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "parallax_catch failed: ${rc}")
endif()
file(STRINGS ${OUT}/summary.csv lines)
foreach(rig parallel verged)
  set(found FALSE)
  foreach(line IN LISTS lines)
    # sensor,predictor,law,speed_band,runs,grasped,grasp_rate,ci_low,ci_high,track_p50_px,
    # track_p95_px,feature_p95_px,misses,misses_reported_ok
    if(line MATCHES "^${rig},default,[a-z_]+,all,([0-9]+),([0-9]+),[^,]+,[^,]+,[^,]+,([^,]+),([^,]+),([^,]+),([0-9]+),([0-9]+)$")
      set(found TRUE)
      set(runs ${CMAKE_MATCH_1})
      set(grasped ${CMAKE_MATCH_2})
      set(p50 ${CMAKE_MATCH_3})
      set(p95 ${CMAKE_MATCH_4})
      set(feature_p95 ${CMAKE_MATCH_5})
      set(misses_ok ${CMAKE_MATCH_7})
      if(NOT runs EQUAL SCENARIOS OR grasped LESS MIN_GRASPED)
        message(FATAL_ERROR
                "${rig}: ${grasped}/${runs} grasps, the target is >= ${MIN_GRASPED}/${SCENARIOS}")
      endif()
      if(p50 GREATER 2)
        message(FATAL_ERROR "${rig}: tracking error median ${p50} px, the target is <= 2 px")
      endif()
      if(p95 GREATER 5)
        message(FATAL_ERROR "${rig}: tracking error p95 ${p95} px, the target is <= 5 px")
      endif()
      if(FROM_PIXELS AND feature_p95 GREATER 5)
        message(FATAL_ERROR "${rig}: feature error p95 ${feature_p95} px, the target is <= 5 px")
      endif()
      if(NOT misses_ok EQUAL 0)
        message(FATAL_ERROR "${rig}: ${misses_ok} runs ended > 20 mm off with status ok")
      endif()
      message(STATUS "${rig}: ${grasped}/${runs} grasps, tracking p50 ${p50} px, p95 ${p95} px, "
                     "feature p95 ${feature_p95} px")
    endif()
  endforeach()
  if(NOT found)
    message(FATAL_ERROR "no summary row for ${rig},default: ${lines}")
  endif()
endforeach()
