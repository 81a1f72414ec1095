"""Two processes on one ROS 2 topic over DDS (loopback): ros2_peer publish-twist writes
TwistStamped samples through Parallax's writer; ros2_peer echo-twist, started first or
second (a late joiner), decodes their bytes with the .msg layout only. Every sample's fields
must arrive as they were written. Both sides are reliable and transient local: the writer
may match the reader before the reader has matched the writer, and with volatile durability
DDS may then drop the first sample (its documented semantics, not a fault of the test's
subject).

    check_two_processes.py ROS2_PEER
"""
import subprocess
import sys

COUNT = 20


def expected(i):
    return ("twist stamp=%d.%09d frame=parallax_sensor linear=%.6f,%.6f,%.6f "
            "angular=%.6f,%.6f,%.6f" % (i, 1000 * i, 0.001 * i, -0.002 * i, 0.5, 0.0, 0.0,
                                        -0.01 * i))


def run(peer, topic, echo_first):
    procs = []
    order = [("echo-twist", topic), ("publish-twist", topic)]
    if not echo_first:
        order.reverse()
    for mode, t in order:
        extra = ["transient_local"] if mode == "echo-twist" else []
        procs.append(subprocess.Popen([peer, mode, t, str(COUNT)] + extra,
                                      stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                      text=True))
    outs = {}
    for (mode, _), p in zip(order, procs):
        out, _ = p.communicate(timeout=60)
        outs[mode] = (p.returncode, out)
    for mode, (rc, out) in outs.items():
        if rc != 0:
            sys.exit("%s exited %d (echo first: %s):\n%s" % (mode, rc, echo_first, out))
    lines = [l for l in outs["echo-twist"][1].splitlines() if l.startswith("twist ")]
    if len(lines) != COUNT:
        sys.exit("echo-twist printed %d samples, expected %d:\n%s"
                 % (len(lines), COUNT, outs["echo-twist"][1]))
    for i, line in enumerate(lines):
        got = line.rsplit(" bytes=", 1)[0]
        if got != expected(i):
            sys.exit("sample %d: got\n  %s\nexpected\n  %s" % (i, got, expected(i)))
    print("%d samples, echo first: %s: every field as written (%s)"
          % (COUNT, echo_first, lines[-1].rsplit(" ", 1)[1]))


def main():
    peer = sys.argv[1]
    run(peer, "/two_processes/twist", echo_first=True)
    run(peer, "/two_processes/late_joiner", echo_first=False)


if __name__ == "__main__":
    main()
