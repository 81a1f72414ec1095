#!/usr/bin/env python3
"""ctest example_vision_video: parallax_vision from two video files.

    check_vision_video.py PARALLAX_VISION WORK_DIR PORT

1. parallax_vision renders 2 s of the lab scene (the arm at rest) and records both cameras
   (--record) and the feature messages it sends (--log-sent);
2. OpenCV's cv2.VideoWriter writes each camera's recorded frames as a Motion-JPEG AVI, with
   its capture times in the .csv of the same name ('#timestamp [ns]');
3. parallax_vision --source video:LEFT,RIGHT sends the features of those videos (--log-sent).
Asserted: every frame pair is paired and sent, at the recorded capture times (rebased to the
first), every point found in both, each within 0.5 px of the rendered run's (Motion-JPEG is
lossy). Exits 77 (skip) without python3-opencv.
"""
import csv
import os
import shutil
import subprocess
import sys

try:
    import cv2
except ImportError:
    print("python3-opencv is not installed; skipping")
    sys.exit(77)


def rows(path):
    with open(path) as f:
        return list(csv.reader(f))[1:]


def main(exe, work, port):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    ports = ["--feature-port", str(port), "--joint-port", str(port + 1), "--truth-port",
             str(port + 2)]
    rec = os.path.join(work, "recording")
    subprocess.run([exe, "--duration", "2", "--record", rec, "--log-sent",
                    os.path.join(work, "rendered.csv")] + ports, check=True,
                   stdout=subprocess.DEVNULL)
    videos = []
    for cam, name in (("cam0", "left"), ("cam1", "right")):
        entries = rows(os.path.join(rec, cam, "data.csv"))
        first = cv2.imread(os.path.join(rec, cam, "data", entries[0][1]))
        h, w = first.shape[:2]
        path = os.path.join(work, name + ".avi")
        writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"MJPG"), 30.0, (w, h))
        if not writer.isOpened():
            raise SystemExit("cv2.VideoWriter cannot write Motion-JPEG AVI")
        with open(os.path.join(work, name + ".csv"), "w") as times:
            times.write("#timestamp [ns]\n")
            for t, file in entries:
                writer.write(cv2.imread(os.path.join(rec, cam, "data", file)))
                times.write(t + "\n")
        writer.release()
        videos.append(path)
    run = subprocess.run([exe, "--source", "video:" + ",".join(videos), "--log-sent",
                          os.path.join(work, "video.csv")] + ports, capture_output=True, text=True)
    if run.returncode != 0:
        raise SystemExit("parallax_vision --source video: exit %d\n%s%s" % (run.returncode,
                                                                          run.stdout, run.stderr))
    print(run.stdout.strip())
    if "(0 left and 0 right frames unpaired" not in run.stdout:
        raise SystemExit("frames went unpaired")
    rendered, video = rows(os.path.join(work, "rendered.csv")), rows(os.path.join(work, "video.csv"))
    frames = len(rows(os.path.join(rec, "cam0", "data.csv")))
    if len(video) != frames or len(rendered) < frames - 1:
        raise SystemExit("%d frames recorded, %d sent rendered, %d from the videos" %
                         (frames, len(rendered), len(video)))
    worst = 0.0
    t0 = int(rendered[0][0])
    for a, b in zip(rendered, video):
        if int(a[0]) - t0 != int(b[0]):
            raise SystemExit("capture times differ: %s against %s" % (a[0], b[0]))
        for i in range(4):
            base = 1 + 6 * i
            if a[base + 4:base + 6] != ["1", "1"] or b[base + 4:base + 6] != ["1", "1"]:
                raise SystemExit("point %d not found in both images at %s" % (i, a[0]))
            for k in range(4):
                worst = max(worst, abs(float(a[base + k]) - float(b[base + k])))
    if worst > 0.5:
        raise SystemExit("a point from the videos is %.3f px from the rendered one" % worst)
    print("example_vision_video: %d pairs from the videos, at the recorded times; the points "
          "within %.3f px of the rendered run's" % (len(video), worst))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2], int(sys.argv[3])))
