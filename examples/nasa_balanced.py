"""The README's main job from Python: the friction-aware tip relief of the NASA pair.

Equivalent of
    gearopt optimize --config configs/nasa-28t.toml --objective objectives/balanced.toml
followed by a sweep of the perfect involute, the classical long relief and the optimum
over the duty cycle (100–900 lb-in at 4875 rpm, Coulomb friction μ = 0.04), plotted with
matplotlib: p-p pinion LOA and OLOA bearing forces against torque.

    python examples/nasa_balanced.py [--out target/python-example] [--quick]

``--quick`` replaces the optimizer run by the README's optimum (16.29 µm over 5.910 mm)
for a look at the figure in seconds. Writes one PNG (``nasa_balanced.png``) into --out.
"""
import argparse
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import gearopt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs" / "nasa-28t.toml"
OBJECTIVE = ROOT / "objectives" / "balanced.toml"
LBIN = 0.112984829  # N·m per lb-in (for the axis only; the library converts the inputs)


def relief(name, tooth):
    """A design dict the library takes from the optimizer's summary tooth (SI)."""
    t = {"amount_m": tooth["amount_m"], "length_m": tooth["length_m"], "shape": tooth["shape"]}
    return {"name": name, "pinion": t, "gear": dict(t)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="target/python-example")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    if a.quick:
        optimum = relief("optimum", {"amount_m": 16.29e-6, "length_m": 5.910e-3, "shape": "linear"})
    else:
        summary = gearopt.optimize(CONFIG, OBJECTIVE)
        print(f"objective {summary['objective']:.6f} after {summary['evaluations']} evaluations")
        print(summary["recommendation"])
        optimum = relief("optimum", summary["optimum"]["pinion"])
    pair = gearopt.Pair.from_config(CONFIG)
    designs = [d for d in pair.designs("all") if d["name"] in ("none", "long")] + [optimum]
    df = pair.sweep(designs, torque_range="100lbin:900lbin:100lbin", speed="4875rpm", friction="coulomb", mu=0.04)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
    for name, g in df.groupby("design", sort=False):
        ax1.plot(g["torque_Nm"] / LBIN, g["bearing_loa_pp_N"], marker="o", label=name)
        ax2.plot(g["torque_Nm"] / LBIN, g["bearing_oloa_pp_N"], marker="o", label=name)
    ax1.set(xlabel="pinion torque (lb-in)", ylabel="p-p LOA bearing force (N)", title="pinion bearing, LOA")
    ax2.set(xlabel="pinion torque (lb-in)", ylabel="p-p OLOA bearing force (N)", title="pinion bearing, OLOA")
    ax1.legend()
    fig.suptitle("nasa-28t at 4875 rpm, Coulomb μ = 0.04")
    fig.tight_layout()
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "nasa_balanced.png")
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
