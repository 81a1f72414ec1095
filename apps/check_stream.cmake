# parallax_stream → parallax_receive on loopback for each codec: the receiver is started first
# (in the background, through the shell), the streamer sends 1 s at 125 Hz; the receiver must
# report 125 valid packets and no rejection. b-CAP goes out as the bare slvMove stream
# (--no-session): parallax_receive does not answer b-CAP (parallax_rc8_sim does; its tests are
# example_bcap_*). Usage: cmake -DSTREAM=… -DRECEIVE=… -DOUT=… -DPORT=…
foreach(codec raw framed bcap)
  set(extra "")
  if(codec STREQUAL "bcap")
    set(extra "--no-session")
  endif()
  set(log ${OUT}/receive_${codec}.txt)
  file(MAKE_DIRECTORY ${OUT})
  execute_process(COMMAND sh -c "'${RECEIVE}' --port ${PORT} --codec ${codec} --duration 2.5 > '${log}' 2>&1 &
                                 sleep 0.5
                                 '${STREAM}' --port ${PORT} --codec ${codec} ${extra} --duration 1
                                 status=$?
                                 wait
                                 exit $status"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  file(READ ${log} received)
  message(STATUS "${codec}: ${out}${err}${received}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "parallax_stream --codec ${codec} failed (${rc})")
  endif()
  if(NOT received MATCHES "received 125 valid packets, rejected 0")
    message(FATAL_ERROR "parallax_receive --codec ${codec} did not get the 125 packets:\n${received}")
  endif()
endforeach()
