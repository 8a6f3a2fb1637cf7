"""Linearisation of a compiled MuJoCo model: M, K, C from MuJoCo, modes and frequency-domain FRFs.

M comes from ``mj_fullM``; K, C and the sensor maps are the finite-difference Jacobians of
MuJoCo's own inverse dynamics (``mjd_inverseFD``), so they are what MuJoCo integrates, not
numbers copied from the scenario.
"""

from __future__ import annotations

import copy
import functools
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from satsim import numerical
from satsim.simulation import fixed_tendons, krylov, sparsity
from satsim.simulation.plant import Plant
from satsim.simulation.threads import single_threaded

#: Finite-difference step for mjd_inverseFD (m or rad). Joint springs are linear; tendon
#: legs are geometrically nonlinear, so a one-sided difference errs by O(eps / leg length)
#: (1e-5 measured on the isolator). Centred differences (see linearize) cut that to
#: O((eps / L)^2) while round-off stays O(1e-16 / eps).
FD_EPS = 1e-6


@dataclass(frozen=True)
class LinearModel:
    """M qdd + C qd + K q = B u;  s = Sq q + Sv qd + Sa qdd;  y = W0 s + W1 ds/dt + Wu u.

    Shapes: M, K, C (nv x nv); B (nv x n_inputs); Sq, Sv, Sa (nsensordata x nv);
    W0, W1 (n_outputs x nsensordata); Wu (n_outputs x n_inputs).
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    B: np.ndarray
    Sq: np.ndarray
    Sv: np.ndarray
    Sa: np.ndarray
    W0: np.ndarray
    W1: np.ndarray
    Wu: np.ndarray
    translation: np.ndarray  # (3 x nv) generalised displacement of a unit rigid x/y/z shift
    method: str = ""  # how K, C and the sensor maps were differenced
    #: (K, M, C) sparse where ``linearize`` assembled them so, else None (``sparse`` then
    #: converts the dense ones). Not an init field: ``dataclasses.replace`` (a blend of two
    #: linearisations) must not carry the old model's sparse matrices into the new one.
    sparse_kmc: tuple | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def nv(self) -> int:
        return self.M.shape[0]

    @functools.cached_property
    def sparse(self) -> tuple[scipy.sparse.csc_matrix, ...]:
        """(K, M, C) as sparse matrices (the linearisation is mostly zeros on meshes)."""
        if self.sparse_kmc is not None:
            return self.sparse_kmc
        return tuple(scipy.sparse.csc_matrix(A) for A in (self.K, self.M, self.C))

    @functools.cached_property
    def default_modes(self) -> Modes:
        """``modes(self)``, computed once (reports and free-decay poles share it)."""
        return modes(self)

    @functools.cached_property
    def free_decay_poles(self) -> np.ndarray:
        """``poles(self)``, computed once: every dwell of every input fits the same decays."""
        return poles(self)


def lanczos_start(n: int) -> np.ndarray:
    """A fixed start vector for ARPACK's Lanczos (n,): its default start is drawn from the
    operating system's entropy, which moved modes and the speed maps built on them by ~1e-9
    from one run to the next; a seeded random vector has a part along every mode."""
    return np.random.default_rng(0).standard_normal(n)


@numerical.stage("linearisation")
def linearize(plant: Plant, *, qvel: np.ndarray | None = None,
              ctrl: np.ndarray | None = None, coloured: bool = True,
              dense: bool = True) -> LinearModel:
    """Linearise about qpos0 with velocity ``qvel`` (default zero) and controls ``ctrl``
    (default zero), e.g. a spinning rotor held by its speed servo. B is the change of the
    actuator force per unit of each input on top of ``ctrl``.

    K, C and the sensor maps are centred finite differences of MuJoCo's inverse dynamics. With
    ``coloured`` (default) DOFs that no model element couples are perturbed together
    (``sparsity``): tens of evaluations instead of 2 nv on meshes. A random directional
    derivative then checks the result; where the model has parts the colouring does not know,
    or the check fails, every DOF is differenced on its own (``mjd_inverseFD``).

    ``dense=False``: where the assembly is sparse and nv is above DENSE_SOLVE_MAX_NV, M, K
    and C are left as the sparse matrices (3 x 370 MB fewer on the 12-cell cube) for a
    caller that only solves the frequency response (``projected_states``).
    """
    m = copy.copy(plant.model)
    # Inverse dynamics is integrator-independent except for RK4, which mjd_inverseFD rejects.
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    d = mujoco.MjData(m)
    mujoco.mj_resetData(m, d)
    base_ctrl = np.zeros(m.nu) if ctrl is None else np.asarray(ctrl, dtype=float)
    qvel0 = np.zeros(m.nv) if qvel is None else np.asarray(qvel, dtype=float)
    d.qvel[:] = qvel0
    d.ctrl[:] = base_ctrl
    mujoco.mj_forward(m, d)
    nv = m.nv
    M = _dense_mass(m, d) if dense or nv <= DENSE_SOLVE_MAX_NV else None
    jac = method = sparse_kmc = None
    if coloured:
        jac = _coloured_jacobians(m, d, qvel0)
        method = None if jac is None else f"coloured finite differences ({jac[-1]} colours)"
        jac = None if jac is None else jac[:-1]
    if jac is None:
        d.qpos[:] = m.qpos0  # the coloured attempt left d at its last perturbed point
        d.qvel[:] = qvel0
        d.qacc[:] = 0
        d.ctrl[:] = base_ctrl
        mujoco.mj_forward(m, d)
        K, C, Sq, Sv, Sa = _dense_jacobians(m, d)
        M = _dense_mass(m, d) if M is None else M  # at the same state as above
        method = "finite differences per DOF (mjd_inverseFD)"
    else:  # assembled sparse: dense nv^2 work was 1.7 s of 3.9 on the 12-cell cube
        Ks, Cs, Sq, Sv, Sa = jac
        sparse_kmc = (Ks.tocsc(), _sparse_mass(m, d).tocsc(), Cs.tocsc())
        if M is not None:
            K, C = Ks.toarray(), Cs.toarray()
        else:
            K, M, C = sparse_kmc
    # Generalised force per unit of each drive input (actuators are linear in ctrl).
    d.qpos[:] = m.qpos0
    d.qvel[:] = qvel0
    d.qacc[:] = 0
    d.ctrl[:] = base_ctrl
    mujoco.mj_forward(m, d)
    f0 = d.qfrc_actuator.copy()
    B = np.zeros((nv, plant.G.shape[0]))
    for j, pattern in enumerate(plant.G):
        d.ctrl[:] = base_ctrl + pattern
        mujoco.mj_forward(m, d)
        B[:, j] = d.qfrc_actuator - f0
    d.ctrl[:] = base_ctrl
    mujoco.mj_forward(m, d)
    numerical.finite("linearisation", "linearised mass, stiffness or damping matrix", M, K, C, B)
    lin = LinearModel(M=M, K=K, C=C, B=B, Sq=Sq, Sv=Sv, Sa=Sa,
                      W0=plant.W0, W1=plant.W1, Wu=plant.Wu,
                      translation=rigid_translations(m, d), method=method)
    object.__setattr__(lin, "sparse_kmc", sparse_kmc)  # frozen: set once, here
    return lin


def _dense_mass(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
    """M (nv x nv) by ``mj_fullM`` at ``d`` (after mj_forward)."""
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    return M


def _sparse_mass(m: mujoco.MjModel, d: mujoco.MjData) -> scipy.sparse.csr_matrix:
    """M from MuJoCo's own sparse storage (d.M: the lower triangle, row-compressed by
    M_rowadr / M_rownnz / M_colind, after mj_forward), symmetric and full."""
    rows = np.repeat(np.arange(m.nv), m.M_rownnz)
    L = scipy.sparse.csr_matrix((d.M.copy(), (rows, m.M_colind.copy())), shape=(m.nv, m.nv))
    return (L + L.T - scipy.sparse.diags(L.diagonal())).tocsr()


def _dense_jacobians(m: mujoco.MjModel, d: mujoco.MjData) -> tuple[np.ndarray, ...]:
    """(K, C, Sq, Sv, Sa) by ``mjd_inverseFD``, every DOF on its own, centred."""
    nv, ns = m.nv, m.nsensordata
    # mjd_inverseFD differences forward; the mean of a forward (+eps) and a backward (-eps)
    # call is the centred difference, second-order accurate in eps.
    jac = [np.zeros((nv, nv)) for _ in range(3)] + [np.zeros((nv, ns)) for _ in range(3)]
    for eps in (FD_EPS, -FD_EPS):
        part = [np.zeros_like(a) for a in jac]
        d.qacc[:] = 0
        mujoco.mjd_inverseFD(m, d, eps, True, *part, None)
        for a, b in zip(jac, part):
            a += 0.5 * b
    DfDq, DfDv, _, DsDq, DsDv, DsDa = jac
    return DfDq.T.copy(), DfDv.T.copy(), DsDq.T.copy(), DsDv.T.copy(), DsDa.T.copy()


def _inverse(m: mujoco.MjModel, d: mujoco.MjData, qpos: np.ndarray, qvel: np.ndarray,
             qacc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(qfrc_inverse - qfrc_actuator, sensordata) at (qpos, qvel, qacc), as mjd_inverseFD
    with flg_actuation (actuator forces are part of the system, not external)."""
    d.qpos[:] = qpos
    d.qvel[:] = qvel
    d.qacc[:] = qacc
    mujoco.mj_inverse(m, d)
    mujoco.mj_fwdActuation(m, d)
    return d.qfrc_inverse - d.qfrc_actuator, d.sensordata.copy()


#: Relative tolerance of the directional-derivative check of a coloured linearisation.
COLOUR_CHECK_RTOL = 1e-6


def _coloured_jacobians(m: mujoco.MjModel, d: mujoco.MjData, qvel0: np.ndarray):
    """(K, C, Sq, Sv, Sa, n_colours) by coloured centred differences, or None where the model
    has parts the pattern does not cover or the directional check fails.

    Fixed tendons with a linear spring-dashpot are not differenced: their K and C are exact
    from the model (``fixed_tendons``); the rest is differenced on a copy without them. The
    directional check differences the whole model ``m``, so it checks the sum.
    """
    tendons, rest, rest_data = _split_linear_tendons(m, d)
    pat = sparsity.inverse_dynamics_pattern(rest)
    if pat is None or (np.any(qvel0) and _has_angular_momentum_sensor(rest)):
        return None
    nv, ns = m.nv, m.nsensordata
    colour = sparsity.colour_columns(scipy.sparse.vstack([pat.force, pat.sensor]).tocsr())
    n_colours = int(colour.max()) + 1 if nv else 0
    if n_colours >= nv:
        return None
    qpos0 = m.qpos0.copy()
    zero = np.zeros(nv)

    def centred(direction: np.ndarray, kind: str, model=rest, data=rest_data):
        """Centred difference of (force, sensors) along ``direction`` in q, v or qacc."""
        out = []
        for h in (FD_EPS, -FD_EPS):
            q, v, a = qpos0.copy(), qvel0, zero
            if kind == "q":
                mujoco.mj_integratePos(model, q, direction, h)
            elif kind == "v":
                v = qvel0 + h * direction
            else:
                a = h * direction
            out.append(_inverse(model, data, q, v, a))
        (fp, sp), (fm, sm) = out
        return (fp - fm) / (2 * FD_EPS), (sp - sm) / (2 * FD_EPS)

    rows_f, cols_f = pat.force.nonzero()
    rows_s, cols_s = pat.sensor.nonzero()

    def differenced(kind: str, colours: np.ndarray, forces: bool):
        """(F sparse or None, S dense) from one centred difference per colour."""
        n = int(colours.max()) + 1 if len(colours) else 0
        df = np.zeros((n, nv))
        ds = np.zeros((n, ns))
        for c in range(n):
            df[c], ds[c] = centred((colours == c).astype(float), kind)
        F = (scipy.sparse.csr_matrix((df[colours[cols_f], rows_f], (rows_f, cols_f)),
                                     shape=(nv, nv)) if forces else None)
        S = np.zeros((ns, nv))
        S[rows_s, cols_s] = ds[colours[cols_s], rows_s]
        return F, S

    # One thread on purpose: differencing the colours on both cores (MuJoCo releases the GIL)
    # saved 0.8 s of 3.7 alone but made two runs at once 1.56x one alone (bench/threads.py,
    # the runs themselves; 1.06x on one thread).
    K, Sq = differenced("q", colour, True)
    C, Sv = differenced("v", colour, True)
    # d qfrc / d qacc is M (mj_fullM): accelerations are differenced for the sensors only, so
    # only columns that meet in a sensor row must differ in colour (a few, not the mesh's).
    _, Sa = differenced("a", sparsity.colour_columns(pat.sensor), False)
    _subtree_rows(m, d, qpos0, Sq, Sv, Sa)
    if len(tendons.ids):
        Kt, Ct = tendons.matrices()
        K, C = (K + Kt).tocsr(), (C + Ct).tocsr()
    # Directional check: a random direction differenced as a whole, on the whole model, must
    # match the assembly.
    if not _directional_check(lambda u, kind: centred(u, kind, m, d), nv,
                              (("q", K, Sq), ("v", C, Sv), ("a", None, Sa))):
        return None
    return K, C, Sq, Sv, Sa, n_colours


def _split_linear_tendons(m: mujoco.MjModel, d: mujoco.MjData):
    """(linear fixed tendons of ``m``, the model without them, data for it at ``d``'s controls)."""
    tendons = fixed_tendons.linear_fixed_tendons(m)
    rest = fixed_tendons.without(m, tendons) if len(tendons.ids) else m
    rest_data = d
    if len(tendons.ids):
        rest_data = mujoco.MjData(rest)
        rest_data.ctrl[:] = d.ctrl  # the base controls (a speed servo's set point) and
        rest_data.act[:] = d.act  # activations the linearisation is about
    return tendons, rest, rest_data


def _directional_check(centred: Callable[[np.ndarray, str], tuple[np.ndarray, np.ndarray]],
                       nv: int, maps: tuple) -> bool:
    """True where ``centred`` along a random direction matches each (kind, F, S) of ``maps``."""
    u = np.random.default_rng(0).standard_normal(nv)
    for kind, F, S in maps:
        df, ds = centred(u, kind)
        for A, got in ((F, df), (S, ds)):
            if A is None:
                continue
            want = A @ u
            scale = abs(A) @ np.abs(u)
            if np.any(np.abs(got - want) > COLOUR_CHECK_RTOL * scale.max(initial=0.0) + 1e-12):
                return False
    return True


def _has_angular_momentum_sensor(m: mujoco.MjModel) -> bool:
    """Subtree angular momentum depends on the state's velocity through its position
    Jacobian (a spinning rotor's momentum turns with it): ``_subtree_rows`` holds at zero
    velocity only. Linear momentum and centre of mass are exact about a state whose only
    motion spins balanced rotors about their axes (no centre of mass moves, whatever q);
    the directional check refuses the assembly where that is not so."""
    angmom = int(mujoco.mjtSensor.mjSENS_SUBTREEANGMOM)
    return bool(np.any(m.sensor_type == angmom))


def _subtree_rows(m: mujoco.MjModel, d: mujoco.MjData, qpos0: np.ndarray, Sq: np.ndarray,
                  Sv: np.ndarray, Sa: np.ndarray) -> None:
    """Rows of subtree sensors at zero velocity, exactly: centre of mass position and linear
    momentum are the subtree's centre-of-mass Jacobian times q and v; angular momentum is J v."""
    d.qpos[:] = qpos0
    d.qvel[:] = 0
    mujoco.mj_forward(m, d)
    jac = np.zeros((3, m.nv))
    for s in range(m.nsensor):
        kind = int(m.sensor_type[s])
        if kind not in sparsity.SUBTREE_SENSORS:
            continue
        adr = int(m.sensor_adr[s])
        rows = slice(adr, adr + 3)
        Sq[rows] = Sv[rows] = Sa[rows] = 0.0
        if kind == int(mujoco.mjtSensor.mjSENS_SUBTREEANGMOM):
            mujoco.mj_angmomMat(m, d, jac, int(m.sensor_objid[s]))
            Sv[rows] = jac
        else:
            mujoco.mj_jacSubtreeCom(m, d, jac, int(m.sensor_objid[s]))
            (Sq if kind == int(mujoco.mjtSensor.mjSENS_SUBTREECOM) else Sv)[rows] = jac


@single_threaded
def rigid_translations(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
    """(3 x nv): for each world axis, the q-increment that shifts every moving body by 1 m.

    Least squares over the COM Jacobians of all bodies that have DOFs in their chain; this is
    the influence vector r of base-excitation analysis (effective mass = (phi^T M r)^2).
    Bodies held by the ground (pinned vertices) cannot move and are left out.
    """
    mujoco.mj_forward(m, d)
    chains = sparsity.body_chain_dofs(m)  # a body's COM Jacobian is non-zero only there
    blocks = []
    jac = np.zeros((3, m.nv))
    for b in range(1, m.nbody):
        if not len(chains[b]):
            continue
        mujoco.mj_jacBodyCom(m, d, jac, None, b)
        if np.any(jac[:, chains[b]]):
            blocks.append((chains[b], jac[:, chains[b]].copy()))
    if not blocks:
        return np.zeros((3, m.nv))
    n = 3 * len(blocks)
    rows = np.concatenate([np.repeat(np.arange(3 * i, 3 * i + 3), len(c))
                           for i, (c, _) in enumerate(blocks)])
    cols = np.concatenate([np.tile(c, 3) for c, _ in blocks])
    vals = np.concatenate([v.ravel() for _, v in blocks])
    Js = scipy.sparse.csr_matrix((vals, (rows, cols)), shape=(n, m.nv))
    target = np.zeros((n, 3))
    for axis in range(3):
        target[axis::3, axis] = 1.0
    if m.nv <= DENSE_SOLVE_MAX_NV:
        return np.linalg.lstsq(Js.toarray(), target, rcond=None)[0].T
    # Large meshes: J is a few entries per row; minimum-norm least squares by LSQR.
    return np.array([scipy.sparse.linalg.lsqr(Js, target[:, axis], atol=1e-14, btol=1e-14,
                                              iter_lim=10 * m.nv)[0] for axis in range(3)])


#: Above this many DOFs, complex solves use sparse LU.
DENSE_SOLVE_MAX_NV = 300


@single_threaded
def solve_dynamic(lin: LinearModel, freq_hz: float, rhs: np.ndarray) -> np.ndarray:
    """X solving (K - w^2 M + i w C) X = rhs; rhs (nv,) or (nv x n)."""
    w = 2 * np.pi * freq_hz
    if lin.nv <= DENSE_SOLVE_MAX_NV:
        return np.linalg.solve(lin.K - w**2 * lin.M + 1j * w * lin.C, rhs)
    K, M, C = lin.sparse
    return krylov.factorise(K, M, C, w).solve(np.asarray(rhs, dtype=complex))


def steady_state(lin: LinearModel, freq_hz: float, force: np.ndarray) -> np.ndarray:
    """Complex displacement amplitudes X (nv,) for drive u(t) = Im(force e^{iwt})."""
    return solve_dynamic(lin, freq_hz, lin.B @ np.asarray(force, dtype=complex))


def steady_state_unit(lin: LinearModel, freq_hz: float, input_index: int) -> np.ndarray:
    """X (nv,) per unit amplitude of input ``input_index``."""
    return solve_dynamic(lin, freq_hz, lin.B[:, input_index].astype(complex))


def frf(lin: LinearModel, freqs_hz: np.ndarray, input_index: int = 0) -> np.ndarray:
    """Output per unit input ``input_index``, complex, (n_freqs x n_outputs)."""
    return frf_all(lin, freqs_hz)[:, :, input_index]


#: From this many frequencies on, large models use the Krylov projection (krylov.project).
PROJECTION_MIN_FREQS = 16


def frequency_states(lin: LinearModel, freqs_hz: np.ndarray, progress=None) -> np.ndarray:
    """X (n_freqs x nv x n_inputs): displacement amplitudes per unit of every input.

    Small models, or few frequencies: one factorisation per frequency. Large models over many
    frequencies: rational Krylov projection with a residual check at every frequency
    (``krylov``), falling back to direct solves if it does not converge.
    """
    return projected_states(lin, freqs_hz, progress=progress)[0]


@numerical.stage("frequency-domain solve")
@single_threaded
def projected_states(lin: LinearModel, freqs_hz: np.ndarray, *, rtol: float = krylov.RTOL,
                     basis: np.ndarray | None = None, progress=None
                     ) -> tuple[np.ndarray, np.ndarray | None]:
    """``frequency_states`` with the projection's residual tolerance ``rtol`` and a starting
    ``basis`` (``krylov.project``); also returns the projection's basis (None where the
    states were solved directly)."""
    freqs = np.asarray(freqs_hz, dtype=float)
    B = lin.B.astype(complex)
    if lin.nv > DENSE_SOLVE_MAX_NV and len(freqs) >= PROJECTION_MIN_FREQS:
        K, M, C = lin.sparse
        proj = krylov.project(K, M, C, lin.B, freqs, rtol=rtol, basis=basis)
        if proj is not None:
            if progress:
                progress(len(freqs))
            return proj.states, proj.basis
    states = np.empty((len(freqs), lin.nv, B.shape[1]), dtype=complex)
    for i, f in enumerate(freqs):
        states[i] = solve_dynamic(lin, f, B)
        if progress:
            progress(1)
    return states, None


def frf_all(lin: LinearModel, freqs_hz: np.ndarray, *, keep_states: bool = False,
            progress=None):
    """Output per unit of every input, complex, (n_freqs x n_outputs x n_inputs). With
    ``keep_states`` also returns the displacement amplitudes X (n_freqs x nv x n_inputs)
    (e.g. for multisine initial states). ``progress`` is called with the number of
    frequencies done."""
    states = frequency_states(lin, freqs_hz, progress)
    out = outputs_of(lin, states, freqs_hz)
    return (out, states) if keep_states else out


def outputs_of(lin: LinearModel, states: np.ndarray, freqs_hz: np.ndarray) -> np.ndarray:
    """(n_freqs x n_outputs x n_inputs) outputs of the states X (n_freqs x nv x n_inputs)."""
    w = 2 * np.pi * np.asarray(freqs_hz, dtype=float)
    # Matrix products broadcast over the frequencies (np.einsum without optimize loops: 2 s
    # on the cube's 200 lines, these take milliseconds).
    s = (lin.Sq @ states + 1j * w[:, None, None] * (lin.Sv @ states)
         - (w**2)[:, None, None] * (lin.Sa @ states))
    return lin.W0 @ s + 1j * w[:, None, None] * (lin.W1 @ s) + lin.Wu[None]


@dataclass(frozen=True)
class Modes:
    """Modal data, sorted by frequency.

    Attributes:
      frequencies_hz: (n,) undamped natural frequencies from K phi = w^2 M phi.
      shapes: (nv x n) mass-normalised undamped mode shapes.
      damping_ratios: (n,) from the complex eigenvalues of the damped system (-Re s / |s|),
        paired with the undamped modes in order of |s|.
      damped_frequencies_hz: (n,) |Im s| / 2 pi of the same poles.
      effective_mass_kg: (n x 3) effective modal mass for base motion along x, y, z,
        (phi^T M r)^2 with r the rigid translation; sums to the moving mass over all modes.
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    damping_ratios: np.ndarray
    damped_frequencies_hz: np.ndarray
    effective_mass_kg: np.ndarray


def _symmetric(A: np.ndarray) -> np.ndarray:
    return 0.5 * (A + A.T)


#: Above this many DOFs, modes use a sparse shift-invert eigensolver and modal damping.
DENSE_MODES_MAX_NV = 400
#: Shift of the sparse eigensolver (rad/s): far below any flexible mode satsim models.
SHIFT_RAD_S = 2 * np.pi * 0.1
#: Default number of modes for large models.
DEFAULT_SPARSE_MODES = 30


@numerical.stage("modal eigen solve")
@single_threaded
def modes(lin: LinearModel, count: int | None = None) -> Modes:
    """Undamped modes, damping ratios and effective masses of the linearised model.

    Small models (nv <= DENSE_MODES_MAX_NV): all modes, damping from the exact complex poles.
    Large models: the lowest ``count`` modes (default DEFAULT_SPARSE_MODES) by shift-invert
    Lanczos, damping ratios as modal projections phi^T C phi / (2 w) (exact for
    proportional damping, which flex stiffness damping is).
    """
    if lin.nv <= DENSE_MODES_MAX_NV:
        K, M = _symmetric(lin.K), _symmetric(lin.M)
        n = lin.nv if count is None else min(count, lin.nv)
        lam, phi = scipy.linalg.eigh(K, M, subset_by_index=[0, n - 1])
        zeta, fd = _damping(lin, n)
    else:
        n = min(count or DEFAULT_SPARSE_MODES, lin.nv - 2)
        Ks, Ms, Cs = lin.sparse  # sparse throughout: dense 4032^2 work was 2 s of 2.4 on the cube
        Ks, Ms = (_symmetric(A).tocsc() for A in (Ks, Ms))
        # A small negative shift, (2 pi 0.1 Hz)^2, keeps rigid-body (zero) modes off the pole
        # and, being small, leaves the cluster at zero well separated from the first flexible
        # modes (a large shift merged them and Lanczos lost some of the zero modes).
        sigma = -SHIFT_RAD_S**2
        lam, phi = scipy.sparse.linalg.eigsh(Ks, k=n, M=Ms, sigma=sigma, which="LM",
                                             v0=lanczos_start(Ks.shape[0]))
        order = np.argsort(lam)
        lam, phi = lam[order], phi[:, order]
        w = np.sqrt(np.clip(lam, 0.0, None))
        with np.errstate(divide="ignore", invalid="ignore"):
            zeta = np.sum(phi * (Cs @ phi), axis=0) / (2 * w)
        fd = w * np.sqrt(np.clip(1 - zeta**2, 0, None)) / (2 * np.pi)
    freqs = np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi)
    gamma = phi.T @ (lin.sparse[1] @ lin.translation.T)  # (n x 3) participation factors
    return Modes(frequencies_hz=freqs, shapes=phi, damping_ratios=zeta, damped_frequencies_hz=fd,
                 effective_mass_kg=gamma**2)


def state_matrix(lin: LinearModel) -> np.ndarray:
    """(2 nv x 2 nv) dense first-order system matrix [[0, I], [-M^-1 K, -M^-1 C]] of the
    state (dq, qvel): its eigenvalues are the poles s (1/s), its eigenvectors' first nv rows
    the mode shapes in qvel space."""
    nv = lin.nv
    return np.block([[np.zeros((nv, nv)), np.eye(nv)],
                     [-np.linalg.solve(lin.M, lin.K), -np.linalg.solve(lin.M, lin.C)]])


def _damping(lin: LinearModel, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Damping ratios from the state-space poles, lowest |s| first."""
    poles = np.linalg.eigvals(state_matrix(lin))
    oscill = poles[poles.imag > 1e-9 * np.max(np.abs(poles) + 1.0)]
    real = np.sort(poles[np.abs(poles.imag) <= 1e-9 * np.max(np.abs(poles) + 1.0)].real)
    pairs = [(abs(s), -s.real / abs(s), abs(s.imag)) for s in oscill]
    # Overdamped modes show as two real poles: pair neighbours, w = sqrt(s1 s2).
    for a, b in zip(real[::2], real[1::2]):
        wn = np.sqrt(a * b) if a * b > 0 else 0.0
        pairs.append((wn, -(a + b) / (2 * wn) if wn > 0 else np.inf, 0.0))
    pairs.sort()
    pairs = pairs[:n] + [(np.nan, np.nan, np.nan)] * max(0, n - len(pairs))
    zeta = np.array([p[1] for p in pairs])
    fd = np.array([p[2] for p in pairs]) / (2 * np.pi)
    return zeta, fd


def participation(model: mujoco.MjModel, lin: LinearModel, shapes: np.ndarray,
                  groups: dict[str, tuple[str, ...]]) -> dict[str, np.ndarray]:
    """Share of each mode's kinetic energy in each group of bodies, {group: (n_modes,)}.

    Energy of mode phi in DOF set S: sum_{i in S} phi_i (M phi)_i, over phi^T M phi. DOFs of
    bodies in several groups (shared edge vertices) count for each.
    """
    Mphi = lin.M @ shapes
    total = np.einsum("ij,ij->j", shapes, Mphi)
    out = {}
    for name, bodies in groups.items():
        dofs = []
        for b in bodies:
            body = model.body(b)
            dofs.extend(range(int(body.dofadr[0]), int(body.dofadr[0]) + int(body.dofnum[0])))
        dofs = np.array(sorted(set(dofs)), dtype=int)
        out[name] = np.einsum("ij,ij->j", shapes[dofs], Mphi[dofs]) / total
    return out


@numerical.stage("pole eigen solve")
@single_threaded
def poles(lin: LinearModel, count: int | None = None) -> np.ndarray:
    """Complex poles s (rad/s) with Im s >= 0 of the damped linearised model.

    Small models: exact state-space eigenvalues. Large models: the lowest ``count`` modes
    with modal damping, s = -zeta w + i w sqrt(1 - zeta^2).
    """
    if lin.nv <= DENSE_MODES_MAX_NV:
        s = np.linalg.eigvals(state_matrix(lin))
        return s[s.imag >= 0]
    md = lin.default_modes if count is None else modes(lin, count)
    w = 2 * np.pi * md.frequencies_hz
    z = np.clip(np.nan_to_num(md.damping_ratios), 0, 1e6)  # > 1: overdamped, a real pole
    return -z * w + 1j * w * np.sqrt(np.clip(1 - z**2, 0, None))


@numerical.stage("highest-frequency eigen solve")
@single_threaded
def max_angular_frequency(lin: LinearModel) -> float:
    """Largest undamped natural angular frequency (rad/s): sets the explicit step limit 2/w."""
    lam = scipy.linalg.eigh(_symmetric(lin.K), _symmetric(lin.M), eigvals_only=True,
                            subset_by_index=[lin.nv - 1, lin.nv - 1])
    return float(np.sqrt(max(lam[0], 0.0)))
