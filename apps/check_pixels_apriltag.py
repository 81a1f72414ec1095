#!/usr/bin/env python3
"""ctest example_pixels_apriltag: parallax_pixels detect --target apriltag on the images of
tests/vision/apriltag_images.py prints the header image,tag_id,corner,u_px,v_px and every drawn
tag's corners 0-3 and centre c within 0.25 px of the truth; an unknown family exits 2.

    check_pixels_apriltag.py PARALLAX_PIXELS FIXTURE_DIR
"""
import csv
import io
import os
import subprocess
import sys


def main(exe, fixture):
    if not os.path.exists(os.path.join(fixture, "four_tags.pgm")):
        print("no tag images in %s (python3-apriltag missing?); skipping" % fixture)
        return 77
    for name in ("four_tags", "one_tag"):
        image = os.path.join(fixture, name + ".pgm")
        run = subprocess.run([exe, "detect", "--target", "apriltag", image], capture_output=True,
                             text=True)
        if run.returncode != 0:
            raise SystemExit("detect --target apriltag failed (%d): %s" % (run.returncode,
                                                                            run.stderr))
        lines = run.stdout.splitlines()
        if lines[0] != "image,tag_id,corner,u_px,v_px":
            raise SystemExit("header: " + lines[0])
        got = {(r["tag_id"], r["corner"]): (float(r["u_px"]), float(r["v_px"]))
               for r in csv.DictReader(io.StringIO(run.stdout)) if r["image"] == image}
        with open(os.path.join(fixture, name + "_truth.csv")) as f:
            truth = {(r["tag_id"], r["corner"]): (float(r["u_px"]), float(r["v_px"]))
                     for r in csv.DictReader(f)}
        if set(got) != set(truth):
            raise SystemExit("%s: tags and corners %s, drawn %s" % (name, sorted(got),
                                                                    sorted(truth)))
        for key, (u, v) in truth.items():
            du, dv = got[key][0] - u, got[key][1] - v
            if (du * du + dv * dv) ** 0.5 > 0.25:
                raise SystemExit("%s: tag %s corner %s is %.3f px off" % (name, key[0], key[1],
                                                                       (du * du + dv * dv) ** 0.5))
    bad = subprocess.run([exe, "detect", "--target", "apriltag", "--family", "tag99h1",
                          os.path.join(fixture, "one_tag.pgm")], capture_output=True, text=True)
    if bad.returncode != 2 or "tag99h1" not in bad.stderr:
        raise SystemExit("an unknown family: exit %d, %s" % (bad.returncode, bad.stderr))
    print("parallax_pixels detect --target apriltag: every drawn corner within 0.25 px")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
