"""Command line: ``python -m satsim {run,validate,modes,generate,compare,replay,study,optimize,
calibrate}``."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import yaml
from tqdm import tqdm

from satsim import numerical
from satsim.errors import NumericalFailure, SatsimError, ScenarioError, Terminated
from satsim.outputs.progress import StageBars
from satsim.scenario import load_raw, study_cases, validate
from satsim.scenario.ranges import likely_cause
from satsim.study.spec import Backend


def _add_common(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", type=Path, help="scenario YAML file")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario field, value parsed as YAML "
                        "(e.g. --set analysis.timestep_s=5e-5); repeatable")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="satsim", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="simulate and write a run folder (FRF table, summary, plot)")
    _add_common(p)
    p.add_argument("--out", type=Path, help="run folder (default runs/<name>/)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p = sub.add_parser("validate", help="check a scenario and exit")
    _add_common(p)
    p = sub.add_parser("modes", help="modal frequencies of the generated MuJoCo model")
    _add_common(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--count", type=int, default=None, help="number of modes (default all)")
    p.add_argument("--png", type=Path, default=None,
                   help="write the first six plate mode shapes (plate models) to this PNG")
    p.add_argument("--uff", type=Path, default=None,
                   help="write nodes, mode shapes and trace lines to this universal file "
                        "(datasets 15, 55, 82; docs/uff.md)")
    p.add_argument("--rerun", type=Path, default=None, metavar="RRD",
                   help="write a Rerun recording animating each mode (one timeline per mode)")
    p = sub.add_parser("compare", help="overlay two runs' FRFs (change of their band means), "
                       "or correlate a run with a measured FRF file")
    p.add_argument("run_a", type=Path, help="reference run folder (e.g. runs/cube_rigid)")
    p.add_argument("run_b", type=Path, metavar="RUN_B|MEASURED",
                   help="run folder to compare (e.g. runs/cube_elastic), or a measured FRF "
                        "file: UFF dataset 58 (.uff/.unv) or a CSV in the frf.csv layout")
    p.add_argument("--out", type=Path, help="folder for compare.png/json (default "
                   "runs/compare_<A>_vs_<B>/)")
    p = sub.add_parser("verify", help="check every claimed figure against its independent "
                       "reference at the claimed tolerance (verification.md / .json)")
    p.add_argument("--quick", action="store_true", help="the fast cases only (a few minutes)")
    p.add_argument("--case", dest="cases", action="append", metavar="NAME",
                   help="run only this case (repeatable)")
    p.add_argument("--out", type=Path, default=Path("runs") / "verification",
                   help="report folder (default runs/verification/)")
    p.add_argument("--set", dest="overrides", action="append", default=[],
                   metavar="CASE:KEY=VALUE", help="override a field of one case's model (not "
                   "its reference), e.g. plate_ss:model.plate.mass=55; the case should fail")
    p = sub.add_parser("replay", help="open a run's recording.rrd in the Rerun viewer")
    p.add_argument("run_dir", type=Path, help="run folder written by `satsim run`, or an .rrd "
                   "file (e.g. from `satsim modes FILE --rerun OUT.rrd`)")
    p = sub.add_parser("generate", help="write the generated MJCF only")
    _add_common(p)
    p.add_argument("--out", type=Path, required=True, help="MJCF file to write")
    p = sub.add_parser("study", help="run many cases (grid or random) of a study file; results "
                       "table and plots")
    _add_study(p)
    p = sub.add_parser("optimize", help="find the parameters of a study file that minimise its "
                       "objective under its constraints")
    _add_study(p)
    p = sub.add_parser("calibrate", help="fit scenario values to a measured FRF through the "
                       "linearised model (docs/calibrate.md)")
    _add_common(p)
    p.add_argument("measured", type=Path, help="measured FRF file: UFF dataset 58 (.uff/.unv) "
                   "or a CSV in the frf.csv layout")
    p.add_argument("--param", dest="params", action="append", default=[], metavar="KEY=LO:HI",
                   help="a scenario value to fit within LO..HI (key path as --set takes it; "
                        "fitted in log10 where HI/LO >= 10); repeatable")
    p.add_argument("--band", metavar="LO:HI", help="fit over LO..HI Hz only (default: every "
                   "measured line)")
    p.add_argument("--objective", default="logmag", choices=["logmag", "complex", "frac", "peak"],
                   help="log-magnitude error (default), complex error, 1 - FRAC, or peak "
                        "frequencies")
    p.add_argument("--starts", type=int, default=None, help="Latin-hypercube starts (default "
                   "2 per parameter, at least 8)")
    p.add_argument("--seed", type=int, default=0, help="seed of the starts")
    p.add_argument("--workers", type=int, default=None, help="processes (default all cores)")
    p.add_argument("--out", type=Path, help="output folder (default runs/calibrate_<name>/)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def _add_study(p: argparse.ArgumentParser) -> None:
    p.add_argument("study", type=Path, help="study YAML file (docs/study.md)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a field of the study file (e.g. --set sampling.samples=500)")
    p.add_argument("--out", type=Path, help="output folder (default runs/<name>/)")
    p.add_argument("--backend", choices=["local", "dask"],
                   help="where cases run (default: the file's execution.backend, else local)")
    p.add_argument("--address", help="Dask scheduler address, e.g. tcp://host:8786 "
                   "(implies --backend dask)")
    p.add_argument("--workers", type=int, help="local processes, or LocalCluster workers "
                   "(default all cores)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _load(args):
    raw = load_raw(args.scenario, args.overrides)
    scenario = validate(raw, source=str(args.scenario))
    args.validated = scenario  # for main's NumericalFailure hint
    return raw, scenario, study_cases(raw, scenario)


def _checked(cases) -> list:
    """Each case checked as the run checks it before stepping (``preflight.prepare``: the
    model it steps; what the check built is kept for a single case only, to bound memory)."""
    from satsim.methods import Checked
    from satsim.preflight import prepare

    out = [prepare(case) for _, case in cases]
    return out if len(out) == 1 else [Checked(p.generated) for p in out]


def cmd_validate(args) -> int:
    from satsim.methods import method_of

    _, scenario, cases = _load(args)
    _checked(cases)
    what = method_of(scenario).describe(scenario)
    print(f"{args.scenario}: ok ({scenario.name}, {len(cases)} case(s), {what})")
    return 0


def cmd_modes(args) -> int:
    from satsim.pipeline.frf import build
    from satsim.simulation.linear import modes, participation

    _, scenario, _ = _load(args)
    generated, plant, lin = build(scenario)
    result = modes(lin, args.count)
    shares = participation(plant.model, lin, result.shapes, generated.groups)
    if args.png is not None:
        if plant.model.nflex == 0:
            raise ScenarioError(f"--png: {scenario.name} has no plate (flex) to draw")
        from satsim.outputs.modes.plots import plot_mode_shapes

        args.png.parent.mkdir(parents=True, exist_ok=True)
        plot_mode_shapes(args.png, plant.model, result, count=6, skip_below_hz=0.1,
                         title=f"{scenario.name}: plate-normal mode shapes")
    if args.uff is not None:
        from satsim.outputs.modes.uff import write_modes_uff

        n = write_modes_uff(args.uff, plant.model, result, name=scenario.name)
        print(f"wrote {args.uff} ({n} modes)", file=sys.stderr)
    if args.rerun is not None:
        from satsim.outputs.modes.recording import write_mode_recording

        n = write_mode_recording(args.rerun, plant.model, result, name=scenario.name)
        print(f"wrote {args.rerun} ({n} modes)", file=sys.stderr)
    from satsim.analysis.mode_groups import mode_groups

    groups = mode_groups(result.frequencies_hz, shares) if shares else []
    group_of = {i: g for g in groups for i in g.indices}
    normal = 1  # world y: the plate normal (the paper's Y)
    if args.json:
        print(json.dumps({
            "scenario": scenario.name,
            "frequencies_hz": result.frequencies_hz.tolist(),
            "damping_ratios": result.damping_ratios.tolist(),
            "damped_frequencies_hz": result.damped_frequencies_hz.tolist(),
            "effective_mass_kg": result.effective_mass_kg[:, normal].tolist(),
            "effective_mass_direction": "y (plate normal)",
            **({"mode_groups": [{"modes": [i + 1 for i in g.indices],
                                 "frequencies_hz": list(g.frequencies_hz), "lead": g.label,
                                 "lead_share": g.lead_share, "energy_share": g.shares}
                                for g in groups],
                "energy_share": {g: v.tolist() for g, v in shares.items()}} if shares else {}),
        }, indent=2))
    else:
        print(f"{'mode':>4}  {'f_undamped (Hz)':>16}  {'damping ratio':>13}  {'f_damped (Hz)':>14}"
              f"  {'m_eff,y (kg)':>12}"
              + ("  group: led by (share of the group's kinetic energy)" if shares else ""))
        for i, (f, z, fd) in enumerate(zip(result.frequencies_hz, result.damping_ratios,
                                           result.damped_frequencies_hz)):
            part = ""
            if shares:
                g = group_of[i]
                span = (f"{g.indices[0] + 1}" if len(g.indices) == 1
                        else f"{g.indices[0] + 1}-{g.indices[-1] + 1}")
                share = "" if g.label.startswith("rigid") else f" ({g.lead_share:.0%})"
                part = f"  [{span}] {g.label}{share}" if i == g.indices[0] else f"  [{span}]"
            print(f"{i + 1:>4}  {f:>16.6g}  {z:>13.4g}  {fd:>14.6g}  "
                  f"{result.effective_mass_kg[i, normal]:>12.4g}{part}")
    return 0


def cmd_generate(args) -> int:
    _, _, cases = _load(args)
    generated = _checked(cases)[0].generated  # what `run` steps and writes (a study: case 0)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(generated.xml)
    print(f"wrote {args.out}")
    return 0


def cmd_run(args) -> int:
    """The one run-folder assembly of ``satsim run``, every method: in a scratch folder that
    becomes the run folder only when everything is written (``atomic_directory``), the
    scenario as run (``scenario.yaml``), the method's run, the generated model's MJCF
    (``model.xml``), the method's products, then ``summary.json``."""
    from satsim.methods import method_of
    from satsim.outputs.run_folder import atomic_directory, write_summary

    raw, scenario, cases = _load(args)
    prepared = _checked(cases)  # every case, before any runs
    method = method_of(scenario)
    out = args.out or Path("runs") / scenario.name
    t0 = time.perf_counter()
    with atomic_directory(out) as tmp:
        scenario_text = yaml.safe_dump(raw, sort_keys=False)
        (tmp / "scenario.yaml").write_text(scenario_text)
        with StageBars(scenario.name, disable=args.quiet) as bars:
            result = method.run(cases, prepared, bars)
        (tmp / "model.xml").write_text(prepared[0].generated.xml)
        summary = method.write(tmp, scenario, result, scenario_text, t0)
        write_summary(tmp / "summary.json", summary)
    print(f"wrote {out}/ ({summary['wall_time_s']:.1f} s)")
    return 0


def _load_study(args, purpose: str):
    from satsim.study import load_study

    execution = {}  # command-line flags override the file's execution section
    if args.address is not None:
        execution.update(backend="dask", address=args.address)
    if args.backend is not None:
        execution["backend"] = args.backend
        if args.backend == Backend.LOCAL:
            execution["address"] = None
    if args.workers is not None:
        execution["workers"] = args.workers
    return load_study(args.study, args.overrides, purpose=purpose, execution=execution)


def cmd_study(args) -> int:
    from satsim.study import prepare_cases, run_study

    study = _load_study(args, "study")
    cases = prepare_cases(study)  # every case validated before any runs
    out = args.out or Path("runs") / study.spec.name
    with tqdm(total=len(cases), unit="case", disable=args.quiet, desc=study.spec.name,
              file=sys.stderr) as bar:
        summary = run_study(study, cases, out, progress=bar.update)
    failed = len(summary["failed_cases"])
    print(f"wrote {out}/ ({summary['cases']} cases{f', {failed} failed' if failed else ''}, "
          f"{summary['execution']['backend']}, {summary['wall_time_s']:.1f} s)")
    best = summary.get("best_feasible_case")
    if best is not None:
        values = ", ".join(f"{k} = {v:.6g}" for k, v in best["values"].items())
        name = study.spec.objective.output
        print(f"best feasible case {best['case']}: {values}: {name} = {best['outputs'][name]:.6g}")
    return 0


def cmd_optimize(args) -> int:
    from satsim.study import run_optimize

    study = _load_study(args, "optimize")
    spec = study.spec
    opt = spec.optimizer
    # An upper bound: differential evolution usually converges before maxiter.
    total = (opt.popsize * len(spec.parameters) * (opt.maxiter + 1) + opt.polish_maxiter
             + (1 + (spec.reference is not None)) * (1 + len(spec.verify)))
    out = args.out or Path("runs") / spec.name
    with tqdm(total=total, unit="case", disable=args.quiet, desc=spec.name,
              file=sys.stderr) as bar:
        def progress(n: int) -> None:
            bar.update(min(n, bar.total - bar.n))

        result = run_optimize(study, out, progress=progress)
        bar.total = bar.n  # converged before the bound: end the bar full
        bar.refresh()
    ref = result["reference"]
    print(f"{'':<24}{'optimum':>14}" + (f"  {ref['label']}" if ref else ""))
    rows = [(k, result["optimum"]["values"][k], ref["values"][k] if ref else None)
            for k in result["optimum"]["values"]]
    rows += [(k, v, ref["outputs"][k] if ref else None)
             for k, v in result["optimum"]["outputs"].items()]
    for name, a, b in rows:
        fa = "n/a" if a is None else f"{a:.6g}"
        fb = "" if not ref else ("n/a" if b is None else f"{b:.6g}")
        print(f"{name:<24}{fa:>14}  {fb}")
    print(f"feasible: optimum {result['optimum']['feasible']}"
          + (f", {ref['label']} {ref['feasible']}" if ref else ""))
    print(f"wrote {out}/ ({result['search']['evaluations']} cases, "
          f"{result['wall_time_s']:.1f} s)")
    return 0


def cmd_calibrate(args) -> int:
    from satsim.calibrate import calibrate

    out = args.out or Path("runs") / f"calibrate_{args.scenario.stem}"
    with tqdm(unit="evaluation", disable=args.quiet, desc="calibrate", file=sys.stderr) as bar:
        summary = calibrate(args.scenario, args.measured, args.params, out, band=args.band,
                            objective=args.objective, starts=args.starts, seed=args.seed,
                            workers=args.workers, overrides=args.overrides,
                            progress=lambda stage, total: bar.update)
    width = max(len(k) for k in summary["parameters"])
    for key, row in summary["parameters"].items():
        ci = row["ci95"]
        text = f"[{ci[0]:.6g}, {ci[1]:.6g}]" if ci else "n/a"
        flag = "" if row["identifiable"] else "  NOT IDENTIFIABLE"
        print(f"{key:<{width}}  {row['initial']:.6g} -> {row['value']:.6g}  95 % {text}{flag}")
    for item in summary["non_identifiable"]:
        print(f"not identifiable: {', '.join(item['parameters'])}: {item['why']}")
    obj = summary["objective"]
    print(f"objective ({obj['kind']}): {obj['before']:.6g} -> {obj['after']:.6g}")
    print(f"wrote {out}/ ({summary['search']['evaluations']} evaluations, "
          f"{summary['wall_time_s']:.1f} s)")
    return 0


def cmd_compare(args) -> int:
    from satsim.outputs.compare.runs import compare_runs

    if args.run_b.is_file():
        return _compare_measured(args)
    out = args.out or Path("runs") / f"compare_{args.run_a.name}_vs_{args.run_b.name}"
    result = compare_runs(args.run_a, args.run_b, out)
    for key, unit in (("mean_accel_change_percent", "%"), ("mean_transmissibility_change_db", "dB")):
        for sensor, value in result.get(key, {}).items():
            print(f"{key.replace('_', ' ')} [{sensor}]: {value:+.1f} {unit}")
    print(f"wrote {out}/compare.png, compare.json")
    return 0


def _compare_measured(args) -> int:
    """satsim compare RUN_DIR MEASURED: correlation with a measured FRF file."""
    from satsim.outputs.compare.measured import compare_measured

    # A run folder's own export (frf.uff, frf.csv) is named after its folder.
    label = args.run_b.parent.name if args.run_b.stem == "frf" else args.run_b.stem
    out = args.out or Path("runs") / f"compare_{args.run_a.name}_vs_{label}"
    result = compare_measured(args.run_a, args.run_b, out)
    for row in result["matched"]:
        shifts = ", ".join(f"{p['model_hz']:.4g} Hz {p['shift_percent']:+.2f} %"
                           for p in row["peaks"] if p["shift_percent"] is not None)
        print(f"{row['output']}: FRAC {row['frac']:.4f}, mean |dB diff| "
              f"{row['mean_abs_db_difference']:.2f} dB over {row['band_hz'][0]:.4g}-"
              f"{row['band_hz'][1]:.4g} Hz" + (f"; peak shifts {shifts}" if shifts else ""))
    print(f"wrote {out}/compare.png, compare.json")
    return 0


def cmd_verify(args) -> int:
    from satsim.verify import tolerance_used, verify

    overrides: dict[str, list[str]] = {}
    for item in args.overrides:
        case, sep, setting = item.partition(":")
        if not sep or "=" not in setting:
            raise ScenarioError(f"--set {item}: expected CASE:key.path=value")
        overrides.setdefault(case, []).append(setting)
    report = verify(args.out, args.quick, only=args.cases, overrides=overrides,
                    progress=lambda c: print(f"verify: {c.name} ({c.title})", file=sys.stderr))
    for c in report["cases"]:
        worst = max(c["checks"], key=tolerance_used)
        print(f"{c['case']:<14} {'pass' if c['passed'] else 'FAIL'}  {worst['name']}: "
              f"{worst['measured']:.3g} {worst['unit']} ({worst['bound']} {worst['tolerance']:g}) "
              f"[{c['wall_s']:.1f} s]")
    print(f"wrote {args.out}/verification.md, verification.json")
    if not report["passed"]:
        print(f"satsim verify: failed: {', '.join(report['failed_cases'])}", file=sys.stderr)
        return 1
    return 0


def cmd_replay(args) -> int:
    from satsim.outputs.replay import replay

    return replay(args.run_dir)


def _collect_mujoco_warnings() -> list[str]:
    """MuJoCo's warnings, kept instead of printed as they come: a numerical failure names the
    first in its one line; a command that ends well prints each distinct one once."""
    import mujoco

    warned: list[str] = []

    def keep(text: str) -> None:
        text = " ".join(text.split())
        if text not in warned:
            warned.append(text)

    mujoco.set_mju_user_warning(keep)
    return warned


def _restore_mujoco_warnings() -> None:
    """MuJoCo's own warning printer back (main() may run again in the same process)."""
    import mujoco

    mujoco.set_mju_user_warning(None)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    handler = {"run": cmd_run, "validate": cmd_validate, "modes": cmd_modes,
               "generate": cmd_generate, "replay": cmd_replay, "verify": cmd_verify,
               "compare": cmd_compare,
               "study": cmd_study, "optimize": cmd_optimize,
               "calibrate": cmd_calibrate}[args.command]
    warned = _collect_mujoco_warnings()
    try:
        try:
            code = handler(args)
            for w in warned:
                print(f"satsim {args.command}: MuJoCo warning: {w}", file=sys.stderr)
            return code
        except Exception as err:  # a library failure outside any stage: one line too
            failure = numerical.as_failure(err, "an unnamed stage")
            if failure is None or failure is err:
                raise
            raise failure from err
    except NumericalFailure as err:
        scenario = getattr(args, "validated", None)
        if err.hint is None and scenario is not None:
            err.hint = likely_cause(scenario)
        said = f" (MuJoCo warned: {warned[0]})" if warned else ""
        print(f"satsim {args.command}: error: {err}{said}", file=sys.stderr)
        return err.exit_code
    except SatsimError as err:
        print(f"satsim {args.command}: error: {err}", file=sys.stderr)
        return err.exit_code
    except (KeyboardInterrupt, Terminated) as err:  # scratch folders are gone by now
        what = "terminated (SIGTERM)" if isinstance(err, Terminated) else "interrupted"
        print(f"satsim {args.command}: {what}", file=sys.stderr)
        return err.code if isinstance(err, Terminated) else 130
    finally:
        _restore_mujoco_warnings()
