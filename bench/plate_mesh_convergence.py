"""Plate mesh convergence: first six frequencies vs mesh density, stable timestep and step cost.

For the 1 m x 1 m, 50 kg paper plate, simply supported and clamped, at increasing mesh
density (``recommended_mesh`` at ``cells`` triangle bases across): the first six bending
frequencies of the linearised MuJoCo model against Kirchhoff theory (Navier; Legendre
Rayleigh-Ritz for clamped), the highest natural frequency omega_max (membrane and bending
separately), the damping ratio of that top mode (flex stiffness damping, default
PlateDamping), the explicit stability limits of Euler and RK4 for it (damped), a check that
MuJoCo stays bounded just below the Euler limit and grows just above it, and the measured
cost of one step (best of 5 timings: the machine may be shared). Also prints the omega_max
coefficients behind ``satsim.modelgen.plate.OMEGA_MAX_COEFFICIENTS``.

Run: .venv/bin/python bench/plate_mesh_convergence.py [--cells 8 12 16 20 24 32] [--quick]
"""

from __future__ import annotations

import argparse
import copy
import time

import mujoco
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from satsim.modelgen import laminate as lam
from satsim.modelgen.plate import explicit_step_limit, plate_mjcf
from satsim.modelgen.plate_mesh import mesh_aspect, recommended_mesh
from satsim.scenario.schema import Analysis, Integrator, Plate, PlateModel
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant
from satsim.theory import plate as theory

A_SIDE, B_SIDE, MASS = 1.0, 1.0, 50.0


def scenario(boundary: str, mesh: tuple[int, int], integrator: str = "Euler") -> tuple:
    model = PlateModel(kind="plate", plate=Plate(size=[A_SIDE, B_SIDE], mass=MASS,
                                                  mesh=list(mesh), boundary=boundary))
    # The bench measures the limit itself: start from a step far below any estimate.
    analysis = Analysis(method="frequency_domain", frequencies_hz=[10.0], timestep_s=1e-7,
                        integrator=integrator)
    return model, analysis


def top_mode(lin: linear.LinearModel, dofs: np.ndarray) -> tuple[float, float]:
    """(omega_max rad/s, its damping ratio) over the given DOFs (M is diagonal: point masses)."""
    K = 0.5 * (lin.K + lin.K.T)[np.ix_(dofs, dofs)]
    C = 0.5 * (lin.C + lin.C.T)[np.ix_(dofs, dofs)]
    s = 1.0 / np.sqrt(np.diag(lin.M)[dofs])
    A = scipy.sparse.csr_matrix(K * s[:, None] * s[None, :])
    lam_max, vec = scipy.sparse.linalg.eigsh(A, k=1, which="LA")
    w = float(np.sqrt(lam_max[0]))
    phi = vec[:, 0] * s  # M-normalised mode shape
    return w, float(phi @ C @ phi / (2 * w))


def grows(model: mujoco.MjModel, timestep: float, steps: int = 3000) -> bool:
    """True when Euler from a tiny random velocity grows by 1e3 in ``steps`` steps."""
    m = copy.copy(model)
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    m.opt.timestep = timestep
    d = mujoco.MjData(m)
    d.qvel[:] = 1e-6 * np.random.default_rng(1).standard_normal(m.nv)
    v0 = np.linalg.norm(d.qvel)
    for _ in range(steps):
        mujoco.mj_step(m, d)
        if not np.all(np.isfinite(d.qvel)) or np.linalg.norm(d.qvel) > 1e3 * v0:
            return True
    return False


def step_cost_us(model: mujoco.MjModel, integrator: Integrator, timestep: float,
                 steps: int) -> float:
    """Wall time of one mj_step (us) from a small random initial velocity."""
    m = copy.copy(model)
    m.opt.integrator = {Integrator.EULER: mujoco.mjtIntegrator.mjINT_EULER,
                        Integrator.RK4: mujoco.mjtIntegrator.mjINT_RK4}[integrator]
    m.opt.timestep = timestep
    d = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    d.qvel[:] = 1e-6 * rng.standard_normal(m.nv)
    for _ in range(20):
        mujoco.mj_step(m, d)
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(m, d)
        best = min(best, (time.perf_counter() - t0) / steps * 1e6)
    return best


def reference(boundary: str, shell: lam.EquivalentShell, rho_h: float) -> np.ndarray:
    return theory.kirchhoff_frequencies(A_SIDE, B_SIDE, shell.bending, shell.poisson, rho_h,
                                        boundary=boundary, count=6)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, nargs="+", default=[8, 12, 16, 20, 24, 32])
    ap.add_argument("--steps", type=int, default=150, help="steps per timing (x5, best kept)")
    args = ap.parse_args()

    model0, _ = scenario("simply_supported", (12, 14))
    shell = lam.equivalent_shell(model0.plate.laminate)
    rho_h = MASS / (A_SIDE * B_SIDE)
    c_bend = np.sqrt(shell.bending / rho_h)
    c_mem = np.sqrt(shell.membrane / rho_h)
    print(f"paper plate {A_SIDE} x {B_SIDE} m, {MASS} kg: D = {shell.bending:.1f} N m, "
          f"A = {shell.membrane:.4g} N/m, nu = {shell.poisson:.4f}, rho_h = {rho_h} kg/m^2")
    header = (f"{'boundary':<17}{'cells':>5} {'mesh':>8} {'aspect':>6} {'nv':>5}  "
              f"{'error of modes 1..6 vs Kirchhoff (%)':<44}{'max|e|':>6} "
              f"{'w_bend':>8} {'w_memb':>8} {'zeta':>5} {'dt_Eul':>8} {'dt_RK4':>8} "
              f"{'bound':>5} {'us/Eul':>7} {'us/RK4':>7} {'s/sim-s':>8} {'c_b':>5} {'c_m':>5}")
    print(header)
    print("-" * len(header))
    for boundary in ("simply_supported", "clamped", "free", "elastic"):
        ref = reference(boundary, shell, rho_h) if boundary in ("simply_supported",
                                                                   "clamped") else None
        seen = set()
        for cells in args.cells:
            if boundary in ("free", "elastic") and cells not in (12, 20):
                continue  # stability and cost only
            nx, ny = recommended_mesh(A_SIDE, B_SIDE, boundary, cells=cells)
            if (nx, ny) in seen:
                continue
            seen.add((nx, ny))
            model, analysis = scenario(boundary, (nx, ny))
            plant = compile_plant(plate_mjcf(model, analysis, name="bench"))
            lin = linear.linearize(plant)
            m = plant.model
            ydofs = np.array([m.jnt_dofadr[j] for j in range(m.njnt) if m.jnt_axis[j][1] > 0.5])
            pdofs = np.setdiff1d(np.arange(m.nv), ydofs)
            (w_b, z_b), (w_m, z_m) = top_mode(lin, ydofs), top_mode(lin, pdofs)
            w, zeta = (w_b, z_b) if w_b * (np.sqrt(1 + z_b**2) - z_b) ** -1 > w_m * (
                np.sqrt(1 + z_m**2) - z_m) ** -1 else (w_m, z_m)
            h = A_SIDE / nx
            if ref is not None:
                f = linear.modes(lin, 6).frequencies_hz[:6]
                err = 100 * (f / ref - 1)
                err_txt = " ".join(f"{e:+6.2f}" for e in err)
                emax = f"{np.max(np.abs(err)):6.2f}"
            else:
                err_txt, emax = "(free-edge modes: see tests)", ""
            dt_e = explicit_step_limit(w, zeta, Integrator.EULER)
            dt_r = explicit_step_limit(w, zeta, Integrator.RK4)
            bound = "ok" if (not grows(m, 0.97 * dt_e) and grows(m, 1.03 * dt_e)) else "FAIL"
            us_e = step_cost_us(m, Integrator.EULER, 0.5 * dt_e, args.steps)
            us_r = step_cost_us(m, Integrator.RK4, 0.5 * dt_r, args.steps // 2)
            per_sim_s = us_e * 1e-6 / (0.9 * dt_e)
            print(f"{boundary:<17}{cells:>5} {f'{nx}x{ny}':>8} "
                  f"{mesh_aspect(A_SIDE, B_SIDE, nx, ny):6.3f} {m.nv:>5}  {err_txt:<44}{emax:>6} "
                  f"{w_b:8.3g} {w_m:8.3g} {zeta:5.2f} {dt_e:8.2e} {dt_r:8.2e} {bound:>5} "
                  f"{us_e:7.0f} {us_r:7.0f} {per_sim_s:8.1f} "
                  f"{w_b * h**2 / c_bend:5.2f} "
                  f"{np.sqrt(max(w_m**2 - w_b**2, 0.0)) * h / c_mem:5.2f}", flush=True)
    print("\nw_bend, w_memb: highest natural angular frequency (rad/s) of the bending (y) and "
          "membrane (x, z) DOFs; zeta: damping ratio of the limiting top mode (flex beta of the "
          "default PlateDamping);\ndt_Eul, dt_RK4: explicit stability limits for that mode "
          "(satsim.modelgen.plate.explicit_step_limit); bound: Euler stays bounded at 0.97 "
          "dt_Eul and grows at 1.03 dt_Eul;\nus/Eul, us/RK4: wall time per mj_step on this "
          "machine; s/sim-s: Euler wall seconds per simulated second at 0.9 dt_Eul;\n"
          "c_b = w_bend h^2 / sqrt(D/rho_h), c_m = sqrt(w_memb^2 - w_bend^2) h / sqrt(A/rho_h) "
          "(h = a / nx; the in-plane DOFs carry the bending operator too).")


if __name__ == "__main__":
    main()
