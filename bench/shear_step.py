"""Cost of one Euler step of the cube with core shear, and what its tendon layout saves.

    .venv/bin/python bench/shear_step.py [--rounds 12] [--steps 300] [--cells 12]

The main job's cube (``model.cube.shear: first_order``) against a variant built in the same
run from the same scenario, steps in rounds (the order shuffled each round), medians printed
with their ratio; a copy of satsim's own model, "satsim again", shows the noise floor. The
variant: each Mindlin triangle as the eigenvectors of its whole 9 x 9 matrix instead of
bending terms over its six slopes plus shear terms (modelgen.mindlin.triangle_terms), i.e.
more tendon wraps. (Tried and dropped, 2026-12-21: the rotation joints on a child body of the
flex's vertex body, so that MuJoCo's per-vertex flex work skips them: 0.987 of satsim's step,
within the noise.)
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

from satsim.modelgen import generate, mindlin
from satsim.scenario import load_raw, validate


def whole_element_terms(p, D, sx, sz, vertices, axes, signs=None, keep=None):
    keep = np.ones(9, bool) if keep is None else np.asarray(keep, bool)
    signs = np.ones(9) if signs is None else np.asarray(signs, float)
    k = mindlin.triangle_stiffness(p, D, sx, sz)
    return mindlin.rank_one_terms(k[np.ix_(keep, keep)], np.asarray(vertices)[keep],
                                  np.asarray(axes)[keep], signs[keep])


def step_ms(models: dict[str, mujoco.MjModel], rounds: int, steps: int) -> dict[str, float]:
    datas = {k: mujoco.MjData(m) for k, m in models.items()}
    times: dict[str, list[float]] = {k: [] for k in models}
    for k, m in models.items():
        mujoco.mj_step(m, datas[k], 20)
    order = list(models)
    rng = np.random.default_rng(0)
    for _ in range(rounds):
        rng.shuffle(order)  # no variant always first (or last) in a round
        for k in order:
            m = models[k]
            t = time.perf_counter()
            mujoco.mj_step(m, datas[k], steps)
            times[k].append((time.perf_counter() - t) / steps * 1e3)
    return {k: float(np.median(v)) for k, v in times.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=12)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--cells", type=int, default=12)
    args = ap.parse_args()
    sc = validate(load_raw("scenarios/cube_elastic.yaml", [
        "model.cube.shear=first_order", f"model.cube.cells={args.cells}",
        "analysis.timestep_s=1e-6"]))
    xml = generate(sc).xml
    split = mindlin.triangle_terms
    mindlin.triangle_terms = whole_element_terms
    try:
        whole = generate(sc).xml
    finally:
        mindlin.triangle_terms = split
    models = {"satsim": mujoco.MjModel.from_xml_string(xml),
              "satsim again": mujoco.MjModel.from_xml_string(xml),
              "whole-element terms": mujoco.MjModel.from_xml_string(whole)}
    ms = step_ms(models, args.rounds, args.steps)
    base = ms["satsim"]
    print(f"cube with shear, {args.cells} cells, nv {models['satsim'].nv}; mj_step, median of "
          f"{args.rounds} rounds (order shuffled) of {args.steps} steps")
    for k, m in models.items():
        print(f"  {k:<26} {ms[k]:.3f} ms  ratio to satsim {ms[k] / base:.3f}  tendon wraps "
              f"{int(m.tendon_num.sum())}")


if __name__ == "__main__":
    main()
