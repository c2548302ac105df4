#!/usr/bin/env python3
"""Pressure distribution of the paper's validation condition (its Fig. 3): isolator entrance
Mach 2, total temperature 1480 K, static pressure 0.059 MPa, total phi 0.74 split 0.65/0.35.

Runs `aeroprop engine-duct` (the engine from a given isolator-entrance state) and plots p(x)
and M(x) with the stations marked, to docs/validation-pressure.png. Needs matplotlib.

    cargo build --release -p aeroprop
    python3 tools/plot_validation.py [path/to/aeroprop]
"""

import json
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
PHI = 0.74
ARGS = ["engine-duct", "--m2", "2", "--p2-pa", "59000", "--tt2-k", "1480",
        "--phi1", f"{PHI * 0.65}", "--phi2", f"{PHI * 0.35}"]


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target" / "release" / "aeroprop")
    out = json.loads(subprocess.run([exe, *ARGS], check=True, capture_output=True, text=True).stdout)
    prof, st = out["profile"], out["stations"]
    x = prof["x_m"]
    fig, (ax_p, ax_m) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax_p.plot(x, [p / 1e6 for p in prof["p_Pa"]], color="C0")
    ax_p.set_ylabel("static pressure, MPa")
    ax_p.set_title(f"Validation condition: M2 = 2, Tt = 1480 K, p2 = 0.059 MPa, phi = {PHI} "
                   f"(0.65/0.35)\nmode {out['mode']}, margin {out['margin']:.2f}", fontsize=10)
    ax_m.plot(x, prof["mach"], color="C1")
    ax_m.axhline(1.0, color="grey", lw=0.6, ls=":")
    ax_m.set_ylabel("Mach number")
    ax_m.set_xlabel("x from the isolator entrance, m")
    marks = [("isolator exit", st["isolator_end_m"]), ("injector 1", st["injectors_m"][0]),
             ("injector 2", st["injectors_m"][1]), ("combustor exit", st["combustor_end_m"])]
    if st.get("thermal_throat_m") is not None:
        marks.append(("thermal throat", st["thermal_throat_m"]))
    train = out["shock_train"]
    for ax in (ax_p, ax_m):
        ax.axvspan(train["start_m"], train["end_m"], color="C3", alpha=0.1)
        for name, xs in marks:
            ax.axvline(xs, color="grey", lw=0.6, ls="--")
    for name, xs in marks:
        ax_p.annotate(name, (xs, ax_p.get_ylim()[1]), rotation=90, va="top", ha="right", fontsize=7)
    ax_p.annotate("shock train", (train["start_m"], ax_p.get_ylim()[0]), va="bottom", fontsize=7,
                  color="C3")
    fig.tight_layout()
    path = ROOT / "docs" / "validation-pressure.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
