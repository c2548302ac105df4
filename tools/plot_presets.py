#!/usr/bin/env python3
"""Figures of the paper's four cases, coupled against uncoupled, for the README.

Runs the command line (target/release/aeroprop, built by ./build.sh build) on each preset and
draws the signals the paper's Figs. 7, 9, 10 and 11 show into docs/preset-NAME.png.
Needs matplotlib (pip install matplotlib).
"""
import json
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
CLI = ROOT / "target" / "release" / "aeroprop"
COLOURS = {"coupled": "#c0392b", "uncoupled": "#1f5f8b"}
PANELS = {
    "controller-check": [("altitude_m", "altitude, m"), ("velocity_m_s", "V, m/s"),
                         ("alpha_deg", "alpha, deg"), ("theta_deg", "theta, deg"),
                         ("delta_e_deg", "de, deg"), ("margin", "margin")],
    "fuel-step": [("thrust_N_per_m", "thrust, N/m"), ("thrust_moment_Nm_per_m", "thrust moment, N m/m"),
                  ("delta_e_deg", "de, deg"), ("alpha_deg", "alpha, deg"),
                  ("drag_N_per_m", "drag, N/m"), ("mdot_air_kg_s_per_m", "air flow, kg/(s m)")],
    "elevator-disturbance": [("delta_e_deg", "de, deg"), ("pitch_moment_Nm_per_m", "pitch moment, N m/m"),
                             ("alpha_deg", "alpha, deg"), ("theta_deg", "theta, deg"),
                             ("mdot_air_kg_s_per_m", "air flow, kg/(s m)"), ("thrust_N_per_m", "thrust, N/m")],
    "critical-engine": [("delta_e_deg", "de, deg"), ("margin", "safety margin"),
                        ("alpha_deg", "alpha, deg"), ("mach", "Mach"),
                        ("thrust_N_per_m", "thrust, N/m"), ("mdot_air_kg_s_per_m", "air flow, kg/(s m)")],
}


def run(name):
    scenario = subprocess.run([CLI, "preset", name], check=True, capture_output=True, text=True).stdout
    out = subprocess.run([CLI, "run", "-"], input=scenario, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def plot(name, result):
    fig, axes = plt.subplots(3, 2, figsize=(10, 8), sharex=True)
    for ax, (column, label) in zip(axes.flat, PANELS[name]):
        if column == "altitude_m":
            c = result["runs"][0]["columns"]
            ax.plot(c["t_s"], c["altitude_ref_m"], color="#888888", linewidth=1, label="reference")
        for r in result["runs"]:
            c = r["columns"]
            values = [float("nan") if v is None else v for v in c[column]]
            ax.plot(c["t_s"], values, color=COLOURS[r["model"]], label=r["model"],
                    linestyle="-" if r["model"] == "coupled" else "--")
            for e in r["events"]:
                if e["kind"] == "unstart":
                    ax.axvline(e["t_s"], color=COLOURS[r["model"]], linestyle=":")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.ticklabel_format(useOffset=False, axis="y")
    for ax in axes[-1]:
        ax.set_xlabel("t, s")
    axes[0][0].legend()
    trim = result["trim"]
    fig.suptitle(f"{name}: Mach {trim['mach']:.1f}, {trim['altitude_m'] / 1000:.2f} km, "
                 f"phi1 {trim['phi1']:.2f}, trim alpha {trim['alpha_deg']:.2f} deg")
    fig.tight_layout()
    path = ROOT / "docs" / f"preset-{name}.png"
    fig.savefig(path, dpi=80)
    print(path)


def main():
    names = sys.argv[1:] or list(PANELS)
    for name in names:
        plot(name, run(name))


if __name__ == "__main__":
    main()
