#!/usr/bin/env python3
"""Writes the images test_pil.cpp reads, with another tool than this project (PIL).

    pil_images.py OUT_DIR

- pattern.ppm / pattern.pgm / pattern.png: 37 x 23 pixels whose values follow a formula the
  C++ test knows;
- markers.ppm: four discs (red, green, blue, yellow) drawn by ImageDraw.ellipse on a grey
  background, and markers.csv with the centre of each (the mean of its bounding box, which
  for PIL's integer boxes is the centre of the filled pixel set), and the same as markers.jpg.
Exits 77 (a skip for ctest) when PIL is not installed.
"""
import os
import sys

try:
    from PIL import Image, ImageDraw
except ImportError:
    sys.stderr.write("pil_images.py: python3-pil is not installed; skipping\n")
    sys.exit(77)


def value(u, v, k):
    return [(7 * u + 3 * v) % 256, (u * u + v) % 256, (u + 11 * v) % 256][k]


def main(out):
    os.makedirs(out, exist_ok=True)
    rgb = Image.new("RGB", (37, 23))
    grey = Image.new("L", (37, 23))
    for v in range(23):
        for u in range(37):
            rgb.putpixel((u, v), tuple(value(u, v, k) for k in range(3)))
            grey.putpixel((u, v), value(u, v, 0))
    rgb.save(os.path.join(out, "pattern.ppm"))
    grey.save(os.path.join(out, "pattern.pgm"))
    rgb.save(os.path.join(out, "pattern.png"))  # PNG is lossless: the same values
    img = Image.new("RGB", (200, 150), (128, 128, 128))
    draw = ImageDraw.Draw(img)
    boxes = [("red", (255, 0, 0), (20, 30, 41, 51)), ("green", (0, 255, 0), (120, 25, 135, 44)),
             ("blue", (0, 0, 255), (30, 95, 55, 120)), ("yellow", (255, 255, 0), (140, 100, 151, 109))]
    with open(os.path.join(out, "markers.csv"), "w") as f:
        f.write("marker,u_px,v_px\n")
        for name, colour, (x0, y0, x1, y1) in boxes:
            draw.ellipse((x0, y0, x1, y1), fill=colour)
            f.write(f"{name},{(x0 + x1) / 2},{(y0 + y1) / 2}\n")
    img.save(os.path.join(out, "markers.ppm"))
    img.save(os.path.join(out, "markers.jpg"), quality=95)  # lossy: centres within a fraction of a pixel
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "pil"))
