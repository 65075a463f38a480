"""scripts/paraview-mill.py on the quick run's folder, under xvfb-run and
Debian's pvpython: it writes a state file naming both series and a
screenshot that shows balls (coloured by speed), the lifter outline and a
light, partly loaded back cover; a folder without VTK series is refused
with the missing file named.

    python3 tests/paraview/test_paraview_script.py RUN_DIR
"""
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "paraview-mill.py")


def pv(*args):
    # xvfb-run starts a fresh X server; now and then the first connection comes before it is ready
    # ("bad X server connection"): that is the display, not the script, so it is tried again
    for _ in range(3):
        r = subprocess.run(["xvfb-run", "-a", "pvpython", SCRIPT, *args], capture_output=True, text=True,
                           timeout=300)
        if "bad X server connection" not in r.stdout + r.stderr:
            return r
    return r


def main(run_dir):
    with tempfile.TemporaryDirectory() as tmp:
        state, png = os.path.join(tmp, "mill.pvsm"), os.path.join(tmp, "mill.png")
        r = pv(run_dir, "--state", state, "--screenshot", png, "--size", "500x410")
        assert r.returncode == 0, r.stdout + r.stderr
        text = open(state, encoding="utf-8").read()
        for f in ("particles.pvd", "drum.pvd", "face_force_N", "speed_m_s"):
            assert f in text, f"state file lacks {f}"
        img = np.asarray(Image.open(png).convert("RGB")).astype(float)
        assert img.shape == (410, 500, 3), img.shape
        r_, g_, b_ = img[..., 0], img[..., 1], img[..., 2]
        spread = img.max(axis=2) - img.min(axis=2)
        # viridis balls: blue-green to yellow, green above red for all but the darkest purples
        balls = (spread > 60) & (g_ > r_ + 20)
        outline = img.max(axis=2) < 70  # the lifters' dark outline (and the darkest balls)
        loaded = (r_ > g_ + 40) & (r_ > b_ + 40)  # triangles of the back cover that carry force
        fractions = {k: float(v.mean()) for k, v in (("balls", balls), ("outline", outline), ("loaded", loaded))}
        print("pixel fractions:", fractions)
        assert fractions["balls"] > 0.03, fractions  # about a tenth of the image is balls
        assert fractions["outline"] > 0.005, fractions
        assert fractions["loaded"] > 0.0005, fractions

        # no VTK series: refused, naming the file
        empty = os.path.join(tmp, "empty")
        os.makedirs(empty)
        r = pv(empty)
        assert r.returncode != 0
        assert "particles.pvd: not found" in r.stdout + r.stderr, r.stdout + r.stderr
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
