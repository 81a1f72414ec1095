#!/usr/bin/env python3
"""Writes the recordings test_frame_source.cpp and test_capture.cpp read, with another tool
than this project (OpenCV's cv2.imwrite and cv2.VideoWriter).

    recordings.py OUT_DIR

- stereo/cam0, stereo/cam1: a stereo recording in the EuRoC / ASL layout (data.csv with the
  header '#timestamp [ns],filename', images in data/), 12 left frames at 30 Hz from t0 and
  the right camera 7 ms later with its frame 5 missing; PPM images, 64 x 48, frame k filled
  with the colour (10 k, 255 - 10 k, 100) and the right camera's with (10 k, 255 - 10 k, 200);
- stereo_png/cam0: the left camera again, as PNG;
- video/left.avi: the 12 left frames as Motion-JPEG at 30 fps, left_times.csv their capture
  times (header '#timestamp [ns]'), and truncated.avi, the same file cut after 90 % of its
  bytes;
- frames.csv: k, left time, right time (-1 if missing), the colours.
Exits 77 (a skip for ctest) when python3-opencv or numpy is not installed.
"""
import os
import sys

try:
    import cv2
    import numpy as np
except ImportError:
    sys.stderr.write("recordings.py: python3-opencv (or numpy) is not installed; skipping\n")
    sys.exit(77)

T0 = 1_403_636_579_763_555_584  # a EuRoC-like epoch [ns]
PERIOD = 33_333_333
RIGHT_OFFSET = 7_000_000
FRAMES = 12
MISSING_RIGHT = 5


def frame(k, blue):
    img = np.zeros((48, 64, 3), np.uint8)
    img[:, :] = (blue, 255 - 10 * k, 10 * k)  # OpenCV's BGR order: R = 10 k
    return img


def write_sequence(cam_dir, times, images, ext):
    os.makedirs(os.path.join(cam_dir, "data"), exist_ok=True)
    with open(os.path.join(cam_dir, "data.csv"), "w") as f:
        f.write("#timestamp [ns],filename\n")
        for t, img in zip(times, images):
            name = "%d.%s" % (t, ext)
            if not cv2.imwrite(os.path.join(cam_dir, "data", name), img):
                raise SystemExit("recordings.py: cv2.imwrite failed for " + name)
            f.write("%d,%s\n" % (t, name))


def main(out):
    left_t = [T0 + k * PERIOD for k in range(FRAMES)]
    right_t = [T0 + k * PERIOD + RIGHT_OFFSET for k in range(FRAMES)]
    left = [frame(k, 100) for k in range(FRAMES)]
    right = [frame(k, 200) for k in range(FRAMES)]
    keep = [k for k in range(FRAMES) if k != MISSING_RIGHT]
    write_sequence(os.path.join(out, "stereo", "cam0"), left_t, left, "ppm")
    write_sequence(os.path.join(out, "stereo", "cam1"), [right_t[k] for k in keep],
                   [right[k] for k in keep], "ppm")
    write_sequence(os.path.join(out, "stereo_png", "cam0"), left_t, left, "png")

    video = os.path.join(out, "video")
    os.makedirs(video, exist_ok=True)
    path = os.path.join(video, "left.avi")
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"MJPG"), 30.0, (64, 48))
    if not writer.isOpened():
        raise SystemExit("recordings.py: cv2.VideoWriter cannot write Motion-JPEG AVI")
    for img in left:
        writer.write(img)
    writer.release()
    with open(os.path.join(video, "left_times.csv"), "w") as f:
        f.write("#timestamp [ns]\n")
        for t in left_t:
            f.write("%d\n" % t)
    data = open(path, "rb").read()
    with open(os.path.join(video, "truncated.avi"), "wb") as f:
        f.write(data[: int(len(data) * 0.9)])

    with open(os.path.join(out, "frames.csv"), "w") as f:
        f.write("k,left_ns,right_ns,r,g,left_b,right_b\n")
        for k in range(FRAMES):
            f.write("%d,%d,%d,%d,%d,100,200\n" % (k, left_t[k], right_t[k] if k != MISSING_RIGHT
                                                  else -1, 10 * k, 255 - 10 * k))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    main(sys.argv[1])
