#!/usr/bin/env python3
"""crop_overlays.py TRACK_DIR OUT_DIR: each of TRACK_DIR/overlay/*.png cropped to 240 x 300 px
around the model's outline (the coloured pixels), written to OUT_DIR under the same name. The
full 768 x 576 overlays are 0.6 MB each; the crops are what examples/vtest/overlay/ holds."""
import glob
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

W, H = 240, 300


def main():
    src, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    for path in sorted(glob.glob(os.path.join(src, "overlay", "*.png"))):
        image = mpimg.imread(path)[..., :3]
        colour = np.abs(image[..., 0] - image[..., 1]) + np.abs(image[..., 1] - image[..., 2])
        ys, xs = np.nonzero(colour > 0.3)
        cx, cy = (int(np.median(xs)), int(np.median(ys))) if len(xs) else (image.shape[1] // 2, image.shape[0] // 2)
        x0 = min(max(0, cx - W // 2), image.shape[1] - W)
        y0 = min(max(0, cy - H // 2), image.shape[0] - H)
        mpimg.imsave(os.path.join(out, os.path.basename(path)), image[y0:y0 + H, x0:x0 + W])
    return 0


if __name__ == "__main__":
    sys.exit(main())
