# Runs parallax_own_robot (docs/own_robot.md) on the project's files: an OpenCV-written
# stereo calibration (apps/data/c270_stereo.yml), a hand-eye pose and an arm from its URDF:
# the 7-joint arm with a fixed and a moving target, and the DENSO VP-6242 from its URDF with
# the thesis's hand-eye pose. Each must grasp (exit 0). Then a bad file must exit 1 naming it,
# and a --q0 of the wrong length exit 2.
set(data ${SRC}/apps/data)
set(robots ${SRC}/robots)
function(run expect_rc)
  execute_process(COMMAND ${EXE} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "parallax_own_robot ${ARGN}: exit ${rc}, expected ${expect_rc}\n${out}\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
endfunction()
set(seven --stereo ${data}/c270_stereo.yml --hand-eye ${data}/hand_eye_tool.yaml
          --urdf ${robots}/seven_dof_arm.urdf --base base_link --tip tool0 --q0 0,0.6,0,-1.3,0,0.9,0)
run(0 ${seven})
if(NOT last_out MATCHES "7-joint arm, fixed target: .* \\(grasped\\), joint limits respected")
  message(FATAL_ERROR "unexpected output: ${last_out}")
endif()
run(0 ${seven} --moving)
if(NOT last_out MATCHES "moving .*\\(grasped\\)")
  message(FATAL_ERROR "unexpected output: ${last_out}")
endif()
run(0 --stereo ${data}/c270_stereo.yml --hand-eye ${data}/hand_eye_thesis.yaml --urdf ${robots}/denso_vp6242.urdf
      --base base_link --tip link6 --q0 0,0,2.3,0,0.8,0)
if(NOT last_out MATCHES "6 joints from base_link to link6" OR NOT last_out MATCHES "6-joint arm, fixed target: .*\\(grasped\\)")
  message(FATAL_ERROR "unexpected output: ${last_out}")
endif()
run(1 --stereo ${data}/hand_eye_tool.yaml --hand-eye ${data}/hand_eye_tool.yaml --urdf ${robots}/seven_dof_arm.urdf
      --base base_link --tip tool0 --q0 0,0.6,0,-1.3,0,0.9,0)
if(NOT last_err MATCHES "hand_eye_tool.yaml: K1: missing")
  message(FATAL_ERROR "a bad stereo file was not named: ${last_err}")
endif()
run(2 --stereo ${data}/c270_stereo.yml --hand-eye ${data}/hand_eye_tool.yaml --urdf ${robots}/seven_dof_arm.urdf
      --base base_link --tip tool0 --q0 0,0.6,0)
message(STATUS "parallax_own_robot: grasps with the 7-joint arm and the DENSO from their URDFs")
