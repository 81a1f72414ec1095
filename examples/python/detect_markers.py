#!/usr/bin/env python3
"""The colour-marker detector on an image file: the four default markers (red, green, blue,
yellow; thesis §5.5) found in a PNG, JPEG or PPM read with PIL into a numpy array, which the
detector reads in place.

    PYTHONPATH=build/test/python /usr/bin/python3 examples/python/detect_markers.py \\
        [--out annotated.png] [IMAGE]

Without IMAGE it first draws one (four discs on a noisy grey background) and reads that back.
Prints each marker's centroid and area; --out writes the image with a cross on each centroid.
Exits 77 (skipped) without python3-pil.
"""

import argparse
import pathlib
import sys
import tempfile

import numpy as np

import parallax as px

try:
    from PIL import Image, ImageDraw
except ImportError:
    print("detect_markers: python3-pil is needed to read image files", file=sys.stderr)
    sys.exit(77)


def draw_example(path):
    """Four discs of the default colours, 40 px across, on a noisy grey 640 x 480 image."""
    rng = np.random.default_rng(1)
    img = Image.fromarray(np.clip(100 + rng.normal(0, 5, (480, 640, 3)), 0, 255).astype(np.uint8))
    d = ImageDraw.Draw(img)
    for (u, v), c in zip([(220, 160), (430, 150), (440, 330), (210, 320)],
                         [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 0)]):
        d.ellipse([u - 20, v - 20, u + 20, v + 20], fill=c)
    img.save(path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("image", nargs="?", help="image file (default: draw one)")
    ap.add_argument("--out", help="write the image with the centroids marked here")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = args.image
        if path is None:
            path = pathlib.Path(tmp) / "markers.png"
            draw_example(path)
        image = np.asarray(Image.open(path).convert("RGB"))  # H x W x 3 uint8
    h, w, _ = image.shape
    det = px.MarkerDetector(w, h)  # default markers, HSV test
    status = det.detect(image)
    print(f"{args.image or 'the drawn image'}: {w} x {h}, {status.name}")
    if status != px.Status.ok:
        return 1
    for colour, blob in zip(det.colors, det.blobs):
        if blob.found:
            print(f"  {colour.name:7s} u {blob.u:8.2f}  v {blob.v:8.2f}  area {blob.area:6d} px")
        else:
            print(f"  {colour.name:7s} not found")
    if args.out:
        out = Image.fromarray(image.copy())
        d = ImageDraw.Draw(out)
        for u, v in det.centroids():
            if np.isfinite(u):
                d.line([u - 8, v, u + 8, v], fill=(255, 255, 255), width=2)
                d.line([u, v - 8, u, v + 8], fill=(255, 255, 255), width=2)
        out.save(args.out)
        print(f"wrote {args.out}")
    return 0 if all(b.found for b in det.blobs) else 1


if __name__ == "__main__":
    sys.exit(main())
