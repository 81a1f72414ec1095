#!/usr/bin/env python3
"""A b-CAP client that behaves as DENSO's published Python client does (orin_bcap's
bcapclient.py, read for its facts: its calls, their order and argument types; written here):
TCP, serial numbers from 1, the reserved word 0, every top-level argument prefixed by its
length, a Python list of ints sent as a VT_I4 array, of floats as a VT_R8 array, None as
VT_EMPTY, a str as a BSTR; replies read as SOH, the length, the rest, skipping any whose serial
is not the request's.

It runs the session a lab's script runs against a VP-6242 and checks the simulated RC8's
answers: TakeArm [0, 0] and Motor [1, 0] as lists, slvMove replies in the default format (P:
7 values), then slvRecvFormat 0x0124 as denso_robot_ros sets it (P+J with mini and hand I/O: a
VARIANT array of the 15-value pose and two I4 words).

Usage: bcap_denso_style_client.py HOST PORT. Prints "denso-style client: passed" and exits 0,
or names the first check that failed and exits 1.
"""
import socket
import struct
import sys
import time

VT_EMPTY, VT_I2, VT_I4, VT_R8, VT_BSTR, VT_BOOL, VT_VARIANT, VT_ARRAY = 0, 2, 3, 5, 8, 11, 12, 0x2000
E_TIMEOUT = "timeout"


def fail(what):
    print("denso-style client: FAILED: " + what)
    sys.exit(1)


def variant(arg):
    """One VARIANT: type (u16), count (u32), data."""
    if arg is None:
        return struct.pack("<HI", VT_EMPTY, 1)
    if isinstance(arg, str):
        s = arg.encode("utf-16le")
        return struct.pack("<HII", VT_BSTR, 1, len(s)) + s
    if isinstance(arg, bool):
        return struct.pack("<HIh", VT_BOOL, 1, -1 if arg else 0)
    if isinstance(arg, int):
        return struct.pack("<HIi", VT_I4, 1, arg)
    if isinstance(arg, float):
        return struct.pack("<HId", VT_R8, 1, arg)
    if isinstance(arg, (list, tuple)):
        if all(isinstance(x, int) and not isinstance(x, bool) for x in arg):
            return struct.pack("<HI", VT_I4 | VT_ARRAY, len(arg)) + struct.pack("<%di" % len(arg), *arg)
        if all(isinstance(x, float) for x in arg):
            return struct.pack("<HI", VT_R8 | VT_ARRAY, len(arg)) + struct.pack("<%dd" % len(arg), *arg)
        return struct.pack("<HI", VT_VARIANT | VT_ARRAY, len(arg)) + b"".join(variant(x) for x in arg)
    raise TypeError(arg)


def parse_variant(buf, at):
    vt, count = struct.unpack_from("<HI", buf, at)
    at += 6
    if vt == VT_EMPTY:
        return None, at
    if vt == VT_I4:
        return struct.unpack_from("<i", buf, at)[0], at + 4
    if vt == VT_BSTR:
        n = struct.unpack_from("<I", buf, at)[0]
        return buf[at + 4:at + 4 + n].decode("utf-16le"), at + 4 + n
    if vt == VT_R8 | VT_ARRAY:
        return list(struct.unpack_from("<%dd" % count, buf, at)), at + 8 * count
    if vt == VT_I4 | VT_ARRAY:
        return list(struct.unpack_from("<%di" % count, buf, at)), at + 4 * count
    if vt == VT_VARIANT | VT_ARRAY:
        out = []
        for _ in range(count):
            v, at = parse_variant(buf, at)
            out.append(v)
        return out, at
    fail("reply value of VARIANT type 0x%04x not expected" % vt)


class Client:
    def __init__(self, host, port):
        self.sock = socket.create_connection((host, port), timeout=2.0)
        self.serial = 1

    def call(self, function, args):
        body = b"".join(struct.pack("<I", len(v)) + v for v in (variant(a) for a in args))
        packet = struct.pack("<BIHHiH", 1, 0, self.serial, 0, function, len(args)) + body + b"\x04"
        packet = packet[:1] + struct.pack("<I", len(packet)) + packet[5:]
        self.sock.sendall(packet)
        while True:
            head = self.recv(5)
            if head[0] != 1:
                fail("reply does not start with SOH")
            length = struct.unpack_from("<I", head, 1)[0]
            rest = self.recv(length - 5)
            buf = head + rest
            if buf[-1] != 4:
                fail("reply does not end with EOT")
            serial, _, hresult, argc = struct.unpack_from("<HHiH", buf, 5)
            if serial == self.serial and hresult != 0x00000900:  # S_EXECUTING: wait on
                break
        self.serial = 1 if self.serial >= 0xFFFF else self.serial + 1
        values, at = [], 15
        for _ in range(argc):
            at += 4  # the top-level argument's length
            v, at = parse_variant(buf, at)
            values.append(v)
        if hresult < 0:
            fail("function %d %r: HRESULT 0x%08x" % (function, args[:2], hresult & 0xFFFFFFFF))
        return values

    def recv(self, n):
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                fail("the controller closed the connection")
            data += chunk
        return data

    # The calls of DENSO's client, by function id.
    def service_start(self, option=""):
        self.call(1, [option])

    def service_stop(self):
        self.call(2, [])

    def controller_connect(self, name, provider, machine, option):
        return self.call(3, [name, provider, machine, option])[0]

    def controller_disconnect(self, h):
        self.call(4, [h])

    def controller_getrobot(self, h, name, option=""):
        return self.call(7, [h, name, option])[0]

    def robot_execute(self, h, command, param=None):
        values = self.call(64, [h, command, param])
        return values[0] if values else None

    def robot_release(self, h):
        self.call(84, [h])


def main():
    c = Client(sys.argv[1], int(sys.argv[2]))
    c.service_start("")
    ctrl = c.controller_connect("", "CaoProv.DENSO.VRC", "localhost", "")
    robot = c.controller_getrobot(ctrl, "Arm", "")
    c.robot_execute(robot, "TakeArm", [0, 0])
    c.robot_execute(robot, "Motor", [1, 0])
    joints = c.robot_execute(robot, "CurJnt", None)
    if not isinstance(joints, list) or len(joints) < 6:
        fail("CurJnt gave %r" % (joints,))
    # Slave mode with the controller's default receive format: P.
    c.robot_execute(robot, "slvChangeMode", 0x202)
    q = list(joints[:6]) + [0.0, 0.0]
    pose = None
    for k in range(20):
        q[0] = joints[0] + 0.02 * k
        pose = c.robot_execute(robot, "slvMove", q)
        time.sleep(0.008)  # one point per 8 ms slave cycle, as a lab's timer sends them
    if not isinstance(pose, list) or len(pose) != 7:
        fail("slvMove in the default format P should answer 7 values, got %r" % (pose,))
    reach = (pose[0] ** 2 + pose[1] ** 2 + pose[2] ** 2) ** 0.5
    if not 100.0 < reach < 800.0:
        fail("the P pose's position is %.1f mm from the base, not a VP-6242's reach" % reach)
    c.robot_execute(robot, "slvChangeMode", 0)
    # denso_robot_ros's format: P+J, mini I/O, hand I/O.
    c.robot_execute(robot, "slvRecvFormat", 0x0124)
    c.robot_execute(robot, "slvChangeMode", 0x202)
    reply = None
    for k in range(20):
        q[0] = joints[0] + 0.4 - 0.02 * k
        reply = c.robot_execute(robot, "slvMove", q)
        time.sleep(0.008)
    if not isinstance(reply, list) or len(reply) != 3:
        fail("slvRecvFormat 0x0124 should answer [pose, mini I/O, hand I/O], got %r" % (reply,))
    pj, mini, hand = reply
    if not isinstance(pj, list) or len(pj) != 15 or not isinstance(mini, int) or not isinstance(hand, int):
        fail("0x0124 layout: %r" % (reply,))
    j = pj[7:]
    if abs(j[1] - joints[1]) > 1e-9 or j[6] != 0.0 or j[7] != 0.0:
        fail("the J part of P+J is not the arm's joints: %r" % (j,))
    c.robot_execute(robot, "slvChangeMode", 0)
    c.robot_execute(robot, "Motor", [0, 0])
    c.robot_execute(robot, "GiveArm", None)
    c.robot_release(robot)
    c.controller_disconnect(ctrl)
    c.service_stop()
    print("denso-style client: P pose %s; P+J joints %s" %
          (", ".join("%.2f" % v for v in pose), ", ".join("%.3f" % v for v in j[:6])))
    print("denso-style client: passed")


if __name__ == "__main__":
    main()
