#!/usr/bin/env python3
"""Draws AprilTag images from the tag family's code words and detects them with
python3-apriltag, the other tool test_apriltag.cpp compares Parallax with.

    apriltag_images.py OUT_DIR

Each tag's bitmap is the AprilTag library's own drawing of its code word (apriltag_to_image,
called through ctypes); it is warped into a 640 x 480 grey image by a known homography
(rendered at 4x and area-averaged, so its edges are anti-aliased), blurred (Gaussian,
sigma 0.8 px) and given Gaussian noise (sigma 2 grey levels, seeded). For each image NAME:
- NAME.pgm, the image;
- NAME_truth.csv: tag_id,corner,u_px,v_px, the black border's outer corners mapped by the
  homography, corner 0-3 the tag's bottom-left, bottom-right, top-right and top-left corner as
  drawn (the library's order), and 'c' the centre;
- NAME_python.csv: the same columns as python3-apriltag detects them (decimate 1, no blur,
  edges refined, 1 bit corrected).
Exits 77 (a skip for ctest) when python3-apriltag, python3-opencv, numpy or libapriltag is
missing.
"""
import ctypes
import ctypes.util
import os
import sys

try:
    import apriltag
    import cv2
    import numpy as np
except ImportError as e:
    sys.stderr.write("apriltag_images.py: %s; skipping\n" % e)
    sys.exit(77)


class ImageU8(ctypes.Structure):
    _fields_ = [("width", ctypes.c_int32), ("height", ctypes.c_int32),
                ("stride", ctypes.c_int32), ("buf", ctypes.POINTER(ctypes.c_uint8))]


class Family(ctypes.Structure):
    _fields_ = [("ncodes", ctypes.c_uint32), ("codes", ctypes.POINTER(ctypes.c_uint64)),
                ("width_at_border", ctypes.c_int), ("total_width", ctypes.c_int),
                ("reversed_border", ctypes.c_bool)]


def library():
    path = ctypes.util.find_library("apriltag") or "libapriltag.so.3"
    try:
        lib = ctypes.CDLL(path)
    except OSError:
        sys.stderr.write("apriltag_images.py: libapriltag is not installed; skipping\n")
        sys.exit(77)
    lib.tag36h11_create.restype = ctypes.POINTER(Family)
    lib.apriltag_to_image.restype = ctypes.POINTER(ImageU8)
    lib.apriltag_to_image.argtypes = [ctypes.POINTER(Family), ctypes.c_int]
    return lib


def bitmap(lib, fam, tag_id):
    """The library's drawing of code word `tag_id`: total_width^2 cells, 0 black, 255 white."""
    im = lib.apriltag_to_image(fam, tag_id).contents
    out = np.zeros((im.height, im.width), np.uint8)
    for v in range(im.height):
        for u in range(im.width):
            out[v, u] = im.buf[v * im.stride + u]
    return out


def render(tags, seed, size=(640, 480), scale=4):
    """tags: (bitmap, H) with H mapping cell coordinates (a cell (i, j) spans [i, i+1] x
    [j, j+1]) to image coordinates (the centre of the top-left pixel is (0, 0))."""
    w, h = size
    big = np.full((h * scale, w * scale), 140, np.uint8)
    # Image coordinates x -> supersampled pixel index X = scale (x + 1/2) - 1/2; bitmap pixel
    # index b -> cell coordinate b + 1/2.
    to_big = np.array([[scale, 0, scale / 2 - 0.5], [0, scale, scale / 2 - 0.5], [0, 0, 1]])
    from_index = np.array([[1, 0, 0.5], [0, 1, 0.5], [0, 0, 1]])
    for bm, hom in tags:
        m = to_big @ hom @ from_index
        warped = cv2.warpPerspective(bm, m, (w * scale, h * scale), flags=cv2.INTER_NEAREST,
                                     borderMode=cv2.BORDER_CONSTANT, borderValue=1)
        mask = cv2.warpPerspective(np.full(bm.shape, 255, np.uint8), m, (w * scale, h * scale),
                                   flags=cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT,
                                   borderValue=0)
        big[mask > 0] = warped[mask > 0]
    img = cv2.resize(big, (w, h), interpolation=cv2.INTER_AREA).astype(np.float64)
    img = cv2.GaussianBlur(img, (0, 0), 0.8)
    img += np.random.default_rng(seed).normal(0, 2, img.shape)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)


def homography(centre, side, yaw, tilt_x, tilt_y, total):
    """Cell coordinates of a `total`-cell tag -> image: the tag centred, `side` px across its
    black border, rotated by yaw and given a perspective tilt."""
    c = total / 2.0
    s = side / (total - 2.0)
    to_centre = np.array([[s, 0, -s * c], [0, s, -s * c], [0, 0, 1.0]])
    rot = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1.0]])
    persp = np.array([[1, 0, 0], [0, 1, 0], [tilt_x, tilt_y, 1.0]])
    place = np.array([[1, 0, centre[0]], [0, 1, centre[1]], [0, 0, 1.0]])
    return place @ persp @ rot @ to_centre


def apply(hom, x, y):
    p = hom @ np.array([x, y, 1.0])
    return p[0] / p[2], p[1] / p[2]


def main(out):
    os.makedirs(out, exist_ok=True)
    lib = library()
    fam = lib.tag36h11_create()
    total = fam.contents.total_width
    edge = (total - fam.contents.width_at_border) / 2.0  # the black border's outer edge
    scenes = {
        # four tags, as a square target of four tag centres, mild perspective
        "four_tags": [(3, (200, 150), 90, 0.1, 0.0004, -0.0002), (7, (440, 150), 90, -0.05, 0.0, 0.0003),
                      (11, (440, 330), 90, 0.2, -0.0003, 0.0), (19, (200, 330), 90, 0.0, 0.0002, 0.0002)],
        # one large tag, rotated and strongly tilted (its four corners as the target)
        "one_tag": [(0, (320, 240), 220, 0.6, 0.0009, -0.0006)],
    }
    detector = apriltag.apriltag("tag36h11", decimate=1.0, blur=0.0, refine_edges=True,
                                 maxhamming=1)
    for seed, (name, tags) in enumerate(sorted(scenes.items()), start=1):
        placed = []
        with open(os.path.join(out, name + "_truth.csv"), "w") as f:
            f.write("tag_id,corner,u_px,v_px\n")
            for tag_id, centre, side, yaw, tx, ty in tags:
                hom = homography(centre, side, yaw, tx, ty, total)
                placed.append((bitmap(lib, fam, tag_id), hom))
                lo, hi = edge, total - edge
                # bottom-left, bottom-right, top-right, top-left of the drawn tag (y down)
                for k, (x, y) in enumerate([(lo, hi), (hi, hi), (hi, lo), (lo, lo)]):
                    f.write("%d,%d,%.6f,%.6f\n" % ((tag_id, k) + apply(hom, x, y)))
                f.write("%d,c,%.6f,%.6f\n" % ((tag_id,) + apply(hom, total / 2.0, total / 2.0)))
        img = render(placed, seed)
        if not cv2.imwrite(os.path.join(out, name + ".pgm"), img):
            raise SystemExit("apriltag_images.py: cv2.imwrite failed")
        with open(os.path.join(out, name + "_python.csv"), "w") as f:
            f.write("tag_id,corner,u_px,v_px\n")
            for d in detector.detect(img):
                for k, (u, v) in enumerate(d["lb-rb-rt-lt"]):
                    f.write("%d,%d,%.9f,%.9f\n" % (d["id"], k, u, v))
                f.write("%d,c,%.9f,%.9f\n" % (d["id"], d["center"][0], d["center"][1]))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    main(sys.argv[1])
