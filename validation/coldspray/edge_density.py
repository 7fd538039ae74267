#!/usr/bin/env python3
"""Where the largest density of a single-particle impact sits: per field frame of a run folder,
the largest rho/rho0, how many particles exceed a threshold and at which radius and height they
are, and the largest rho/rho0 near the axis.

Usage (the run of validation/coldspray/README.md, "Stress test"):

    splat run cases/default.toml --set 'body.particle.velocity=["0 m/s","0 m/s","-1200 m/s"]' \
        --set solver.spacing="2 um" --set solver.cfl=0.2 --out out/edge-density
    python validation/coldspray/edge_density.py out/edge-density --rho0 8930

The impact axis is z through x = y = 0 (the quarter model's symmetry line) and the interface is
the substrate's initial top face, z = 0, as in cases/default.toml. Distances are printed in um.
"""

import argparse
import sys

import h5py
import numpy as np


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="run folder holding fields.h5")
    ap.add_argument("--rho0", type=float, required=True, help="reference density (kg/m^3)")
    ap.add_argument("--threshold", type=float, default=1.15, help="rho/rho0 to locate (default 1.15)")
    ap.add_argument("--axis-radius", type=float, default=3.0, help="'near the axis' radius (um, default 3)")
    args = ap.parse_args()
    if not args.rho0 > 0.0:
        print("edge_density.py: --rho0: expected a positive density in kg/m^3", file=sys.stderr)
        return 2
    path = f"{args.run}/fields.h5"
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        print(f"edge_density.py: {path}: cannot open ({e})", file=sys.stderr)
        return 2
    with f:
        frames = sorted(k for k in f.keys() if k.startswith("frame_"))
        if not frames or "density" not in f[frames[0]]:
            print(f"edge_density.py: {path}: expected frames with a 'density' field", file=sys.stderr)
            return 2
        print("t (ns)  max rho/rho0  n > thr  r of those (um)  |z| of those (um)  max near axis")
        for name in frames:
            g = f[name]
            rho = np.asarray(g["density"]) / args.rho0
            x = np.asarray(g["position"]) * 1e6
            r = np.hypot(x[:, 0], x[:, 1])
            z = x[:, 2]
            hot = rho > args.threshold
            near = r < args.axis_radius
            rng = lambda a: f"{a.min():5.1f}-{a.max():5.1f}" if a.size else "     -     "
            print(
                f"{g.attrs['time'] * 1e9:6.2f}  {rho.max():12.4f}  {hot.sum():7d}  {rng(r[hot]):>15}"
                f"  {rng(np.abs(z[hot])):>17}  {rho[near].max() if near.any() else float('nan'):13.4f}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
