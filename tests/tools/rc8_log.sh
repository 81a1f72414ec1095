# Reading parallax_rc8_sim's log in the b-CAP tests (sourced by check_bcap_session.sh and
# check_lab.sh). A log line is "TIME serial=S reserved=R FUNCTION [COMMAND] -> HRESULT ...".

# The function (and Robot_Execute's command) of every request, one a line, in order.
rc8_calls() { awk '{print $4 ($5 == "->" ? "" : " " $5)}' "$1"; }

# The requests after the last slvMove.
rc8_after_last_move() { rc8_calls "$1" | awk '/slvMove/ {buf = ""; next} {buf = buf $0 "\n"} END {printf "%s", buf}'; }

# The orderly b-CAP shutdown (io.md, "The b-CAP session").
RC8_SHUTDOWN_ORDER="Robot_Execute slvChangeMode
Robot_Execute Motor
Robot_Execute GiveArm
Robot_Release
Controller_Disconnect
Service_Stop"
