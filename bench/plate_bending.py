"""MuJoCo's flex bending vs satsim's bending tendons on free, SS and clamped plates.

Prints, per mesh density, the first six elastic plate-normal modes of
- NAFEMS FV12 (free square plate 10 x 10 x 0.05 m steel) against the benchmark and Leissa,
- the paper's 1 m, 50 kg honeycomb plate simply supported and clamped against Navier/Leissa,
with MuJoCo's own flex bending (``elastic2d="both"``) and with satsim's (flex membrane plus
fixed-tendon Kirchhoff bending), and the explicit Euler step limit of each model
(satsim.simulation.stability). Also the energy of a unit twist w = x z against a unit
cylinder w = x^2 / 2 on a patch, which shows the flex's effective Poisson ratio.

Run: .venv/bin/python bench/plate_bending.py [--cells 12 20 32]
"""

from __future__ import annotations

import argparse

import numpy as np

from satsim.modelgen import laminate as lam
from satsim.modelgen import plate as gen
from satsim.scenario.load import load_scenario
from satsim.scenario.schema import Integrator, PlateModel
from satsim.simulation import linear, stability
from satsim.simulation.plant import compile_plant
from satsim.theory import plate as theory

FV12_HZ = np.array([1.622, 2.360, 2.922, 4.233, 4.233, 7.416])
FV12_LEISSA_LAMBDA = np.array([13.468, 19.596, 24.270, 34.801, 34.801, 61.093])


def plate_normal_modes(model: PlateModel, analysis, *, flex_bending: bool, skip: int):
    """(six elastic plate-normal frequencies Hz, Euler step limit s)."""
    plant = compile_plant(gen.plate_mjcf(model, analysis, name="bench",
                                         flex_bending=flex_bending))
    lin = linear.linearize(plant)
    md = linear.modes(lin, 40)
    m = plant.model
    y = np.array([m.jnt_dofadr[j] for j in range(m.njnt) if m.jnt_axis[j][1] > 0.5])
    # kinetic energy share of the plate-normal slides (rotations carry the rotary inertia)
    mass = np.diag(lin.M)[:, None]
    normal = (np.sum(mass[y] * md.shapes[y] ** 2, axis=0)
              > 0.5 * np.sum(mass * md.shapes**2, axis=0))
    f = md.frequencies_hz[normal][skip:skip + 6]
    return f, stability.step_limit(lin, Integrator.EULER).limit_s


def with_cells(scenario, cells: int) -> PlateModel:
    plate = scenario.model.plate.model_copy(update={"cells": cells, "mesh": None})
    return scenario.model.model_copy(update={"plate": plate})


def row(label: str, f: np.ndarray, ref: np.ndarray, dt: float) -> str:
    err = " ".join(f"{e:+6.1f}" for e in 100 * (f / ref - 1))
    return f"  {label:<22} {err}   dt_Euler {dt:.3g} s"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", type=int, nargs="+", default=[12, 20, 32])
    args = ap.parse_args()
    fv12 = load_scenario("scenarios/nafems_fv12.yaml")
    shell = lam.equivalent_shell(fv12.model.plate.laminate)
    leissa = FV12_LEISSA_LAMBDA / (2 * np.pi * 100.0) * np.sqrt(shell.bending / 400.0)
    ss = load_scenario("scenarios/plate_modes_ss.yaml")
    cl = load_scenario("scenarios/plate_modes_clamped.yaml")
    paper = lam.equivalent_shell(ss.model.plate.laminate)
    navier = theory.kirchhoff_frequencies(1.0, 1.0, paper.bending, paper.poisson, 50.0,
                                          boundary="simply_supported")
    clamped = theory.kirchhoff_frequencies(1.0, 1.0, paper.bending, paper.poisson, 50.0,
                                           boundary="clamped")
    print("percent error of the first six elastic plate-normal modes (mode 1 ... 6)")
    for cells in args.cells:
        print(f"cells {cells}")
        for flex in (True, False):
            name = "MuJoCo flex bending" if flex else "satsim tendons"
            f, dt = plate_normal_modes(with_cells(fv12, cells), fv12.analysis,
                                       flex_bending=flex, skip=3)
            print(row(f"FV12 {name}", f, FV12_HZ, dt) + "   (vs NAFEMS)")
            print(row("", f, leissa, dt) + "   (vs Leissa)")
            f, dt = plate_normal_modes(with_cells(ss, cells), ss.analysis, flex_bending=flex,
                                       skip=0)
            print(row(f"SS {name}", f, navier, dt))
            f, dt = plate_normal_modes(with_cells(cl, cells), cl.analysis, flex_bending=flex,
                                       skip=0)
            print(row(f"clamped {name}", f, clamped, dt) + "   (clamp on the true edge)")


if __name__ == "__main__":
    main()
