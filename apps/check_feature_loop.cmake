# The two-process feature loop on loopback: the robot side (servo reading features from UDP)
# is started first in the background, then the vision side; the robot side must converge.
# Usage: cmake -DEXE=… -DOUT=… -P check_feature_loop.cmake
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND sh -c "'${EXE}' --role robot --feature-port 27620 --joint-port 27621 --duration 10 > '${OUT}/robot.txt' 2>&1 &
                               robot=$!
                               sleep 0.3
                               '${EXE}' --role vision --feature-port 27620 --joint-port 27621 --duration 9.5
                               wait $robot"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(READ ${OUT}/robot.txt robot)
message(STATUS "${out}${err}${robot}")
if(NOT rc EQUAL 0 OR NOT robot MATCHES ": converged")
  message(FATAL_ERROR "the feature loop did not converge (${rc})")
endif()
