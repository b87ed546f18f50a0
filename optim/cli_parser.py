"""The command line's arguments: one parser, every subcommand and option with its help text.

Usage errors are one line and exit code 2 (:class:`OneLineErrorParser`), like every other bad input.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from optim.errors import EXIT_BAD_INPUT, one_line, parse_number, shown

DESCRIPTION = """\
Design optimisation of radio-telescope mechanisms. A YAML config names a mechanism model, its
design variables and bounds, objectives, constraints and a solver; `run` writes the Pareto front
as CSV in a new run directory under results/."""

EPILOG = """\
examples:
  python -m optim run configs/qtt.yaml
  python -m optim run configs/qtt.yaml --set algorithm.pop_size=40 --set algorithm.termination.n_gen=20
  python -m optim evaluate configs/qtt.yaml --design r_B1_mm=2709.15,r_B2_mm=2885.22,...
  python -m optim evaluate configs/qtt.yaml --from-csv results/qtt/run-.../pareto.csv --row 0 --json
  python -m optim analyze configs/qtt.yaml --out results/qtt/table3
  python -m optim pick results/qtt/run-… --knee --out design.yaml
  python -m optim analyze configs/qtt.yaml --design design.yaml
  python -m optim report results/qtt/run-… --design design.yaml
  python -m optim evaluate configs/qtt.yaml --design design.yaml --sensitivity
  python -m optim tolerance configs/qtt.yaml --design design.yaml --tolerances configs/tolerances/qtt_shop.yaml
  python -m optim list

exit codes: 0 done, 1 run failed, 2 bad input, 130 interrupted"""


class OneLineErrorParser(argparse.ArgumentParser):
    """argparse with its usage errors on one line, like every other bad input (exit code 2), the values it echoes
    escaped and cut (:func:`optim.errors.one_line`), and an empty value refused rather than read (``--limit ''``
    would choose by no limit, ``--out ''`` write to the current directory)."""

    def error(self, message: str):  # type: ignore[override]
        print(one_line(f"error: {self.prog}: {message} (see {self.prog} --help)"), file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)

    def _get_value(self, action: argparse.Action, arg_string: str):  # type: ignore[override]
        # every value goes through here, options and positionals; the command's own arguments pass the main
        # parser's command action as well, and are checked by the command's parser
        if arg_string == "" and action.default != "" and not isinstance(action, argparse._SubParsersAction):
            name = "/".join(action.option_strings) or action.metavar or action.dest
            leave_out = "; leave the option out for its default" if action.option_strings else ""
            self.error(f"argument {name}: got '', expected a value{leave_out}")
        return super()._get_value(action, arg_string)

    def command_names(self) -> list[str]:
        """The names of the subcommands, in the order they were added (for the line of ``optim`` alone)."""
        return [name for action in self._actions if isinstance(action, argparse._SubParsersAction)
                for name in action.choices]


def percentage(text: str) -> float:
    """``--fail-if-worse PCT``: a finite percentage from 0 to 100 (NaN would turn the gate off, a negative one
    flag equal fronts)."""
    from optim.compare import MAX_PERCENT

    number = parse_number(text)
    if number is None or not 0.0 <= number <= MAX_PERCENT:
        raise argparse.ArgumentTypeError(f"got {shown(text)}, expected a percentage from 0 to {MAX_PERCENT:g}")
    return number


def reference_point(text: str) -> str:
    """``--reference V,V,…``: finite numbers separated by commas (returned as given; their count is checked
    against the fronts' objectives once those are read)."""
    values = [parse_number(part) for part in text.split(",")]
    if not all(v is not None and math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"got {shown(text)}, expected finite numbers separated by commas, one per "
                                         "objective")
    return text


def add_sense_flags(parser: argparse.ArgumentParser) -> None:
    """``--minimize``/``--maximize NAME…`` of ``compare`` and ``plot`` (read by ``optim.cli``)."""
    for flag, sense in (("--minimize", "minimise"), ("--maximize", "maximise")):
        parser.add_argument(flag, nargs="+", action="extend", default=[], metavar="NAME",
                            help=f"objective columns to {sense} (for CSVs without a run.json); repeat the flag, "
                                 "list several, or separate them by commas; a value that names an existing file "
                                 "or directory is taken as a front")


def figure_formats(text: str) -> tuple[str, ...]:
    """``--format png,svg``: figure formats of :data:`optim.plotting.FIGURE_FORMATS`."""
    from optim.plotting import FIGURE_FORMATS as known

    formats = tuple(dict.fromkeys(part.strip().lower() for part in text.split(",")))
    if not formats or any(f not in known for f in formats):
        raise argparse.ArgumentTypeError(f"got {shown(text)}, expected formats among {', '.join(known)} separated by "
                                         "commas")
    return formats


def sample_count(text: str) -> int:
    """``--samples N``: a whole number of Monte Carlo samples within :data:`optim.tolerance.MAX_SAMPLES`."""
    from optim.tolerance import MAX_SAMPLES

    number = parse_number(text)
    if number is None or not number.is_integer() or not 2 <= number <= MAX_SAMPLES:
        raise argparse.ArgumentTypeError(f"got {shown(text)}, expected a whole number from 2 to {MAX_SAMPLES}")
    return int(number)


def probability(text: str) -> float:
    """``--alpha A``: a significance level, strictly between 0 and 1."""
    number = parse_number(text)
    if number is None or not 0.0 < number < 1.0:
        raise argparse.ArgumentTypeError(f"got {shown(text)}, expected a probability between 0 and 1")
    return number


class VersionAction(argparse.Action):
    """``--version``: optim's version and the libraries that change its numbers (imported only when asked)."""

    def __call__(self, parser, namespace, values, option_string=None):  # noqa: ARG002 - argparse's signature
        from optim.results import versions

        found = versions()
        others = ", ".join(f"{name} {version}" for name, version in found.items() if name != "optim")
        print(f"optim {found['optim']} ({others})")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineErrorParser(
        prog="optim", description=DESCRIPTION, epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--debug", action="store_true",
                        help="show the full traceback of an error instead of the one-line message")
    parser.add_argument("--version", action=VersionAction, nargs=0,
                        help="print the version of optim and of the libraries its numbers depend on, and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineErrorParser)

    def add_config(p: argparse.ArgumentParser) -> None:
        p.add_argument("config", metavar="CONFIG", help="YAML config file, e.g. configs/qtt.yaml")
        p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                       help="override a config key before validation (value parsed as YAML); repeatable, "
                            "e.g. --set algorithm.pop_size=50")

    def add_design(p: argparse.ArgumentParser, default_text: str) -> None:
        p.add_argument("--design", metavar="NAME=VALUE,…|FILE",
                       help=f"the design, every variable by name in its unit, or a design file written by "
                            f"`optim pick` ({default_text})")
        p.add_argument("--from-csv", metavar="FILE", type=Path,
                       help="take the design from a row of a CSV with the variables as columns (a pareto.csv)")
        p.add_argument("--row", type=int, default=None, metavar="N",
                       help="row of --from-csv, 0 = first data row (default 0)")

    run = sub.add_parser("run", help="solve a config and write a run directory",
                         description="Solve the config's problem and write pareto.csv, history.csv, "
                                     "config.yaml and run.json to a new run directory; or continue a killed "
                                     "run with --resume RUN_DIR.")
    run.add_argument("config", metavar="CONFIG", nargs="?", help="YAML config file, e.g. configs/qtt.yaml")
    run.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                     help="override a config key before validation (value parsed as YAML); repeatable, "
                          "e.g. --set algorithm.pop_size=50")
    run.add_argument("--resume", type=Path, metavar="RUN_DIR",
                     help="continue an interrupted or killed run from its checkpoint (its own config.yaml; "
                          "ends with the same front as an uninterrupted run)")
    run.add_argument("--force", action="store_true",
                     help="with --resume: resume even though the checkpoint was written under other versions of "
                          "Python, optim or its libraries (or records none), which --resume otherwise refuses; "
                          "the front may then differ from an uninterrupted run's")
    run.add_argument("--out", type=Path, metavar="DIR",
                     help="run directory (must not exist or be empty); default results/<config name>/run-<time>")
    run.add_argument("--seed", type=int, metavar="N", help="random seed (same as --set algorithm.seed=N)")
    run.add_argument("--quiet", action="store_true", help="no progress lines, only the final summary")
    run.add_argument("--verbose", action="store_true", help="let IPOPT print its iterations (nlp and hybrid solvers)")

    ev = sub.add_parser("evaluate", help="objectives, constraints and feasibility of one design",
                        description="Evaluate one design with the same code the solvers use.")
    add_config(ev)
    add_design(ev, "default: the config's reference_design")
    ev.add_argument("--json", action="store_true",
                    help="print one JSON object with keys design, objectives, constraints, feasible (and "
                         "sensitivity with --sensitivity)")
    ev.add_argument("--sensitivity", action="store_true",
                    help="also the exact derivative of every objective and constraint with respect to every design "
                         "variable and declared parameter (payload, centre of mass, E, …) from the CasADi graph, per "
                         "unit and as an elasticity (%% per %%); a worst of several terms at its active term")

    an = sub.add_parser("analyze", help="the problem's own tables and figures for one design",
                        description="Write the problem's analysis tables and figures for one design "
                                    "and say where the design stands against the latest run's front.")
    add_config(an)
    add_design(an, "default: the config's reference_design")
    an.add_argument("--out", type=Path, metavar="DIR",
                    help="output directory (created; default results/<config name>/analysis-<time>)")
    an.add_argument("--against", metavar="OTHER_CONFIG",
                    help="also analyse OTHER_CONFIG's reference design and write a side-by-side comparison "
                         "(comparison.csv, leg_forces_comparison.png); e.g. configs/qtt_traditional.yaml")

    tol = sub.add_parser("tolerance", help="what tolerances do to one design: linearised, Monte Carlo, Sobol' indices",
                         description="Propagate the tolerances of TOL.yaml (per design variable and declared "
                                     "parameter: distribution normal with sigma, or uniform with half_width; also as "
                                     "a percentage of the nominal value) through the model of one design: the "
                                     "linearised standard deviation, 3σ band and worst case of every objective and "
                                     "constraint from the exact Jacobian; N scrambled Sobol samples evaluated in one "
                                     "batch call (mean, standard deviation, 0.135 %% / 99.865 %% quantiles, the "
                                     "probability each constraint holds, sampled against linearised σ); Sobol' "
                                     "indices where SALib is installed (the extra 'uncertainty'). Writes "
                                     "tolerance.json and a histogram per objective and constraint.")
    add_config(tol)
    add_design(tol, "default: the config's reference_design")
    tol.add_argument("--tolerances", required=True, metavar="TOL.yaml",
                     help="the tolerance file, e.g. configs/tolerances/qtt_shop.yaml")
    tol.add_argument("--samples", type=sample_count, default=4096, metavar="N",
                     help="Monte Carlo samples, 2 to 1048576 (default 4096; a power of two keeps Sobol's balance)")
    tol.add_argument("--seed", type=int, default=1, metavar="S", help="seed of the scrambling (default 1)")
    tol.add_argument("--out", type=Path, metavar="DIR",
                     help="output directory (created; default results/<config name>/tolerance-<time>)")

    cmp = sub.add_parser("compare", help="quality indicators of Pareto fronts side by side",
                         description="Hypervolume, IGD+, additive epsilon and coverage of fronts, all normalised the "
                                     "same way, printed with the normalisation used: --bounds if given, else the "
                                     "runs' own problem.hypervolume_bounds if they all record the same, else the "
                                     "union's ideal and nadir (which changes with what is compared). The reference "
                                     "point is 10 % beyond the nadir; --reference gives a fixed one in the "
                                     "objectives' units, and the hypervolume on the raw values. A directory of run "
                                     "directories is a group (e.g. seeds): median, spread, the A12 effect size and "
                                     "a rank-sum test where the group sizes can reach --alpha.")
    cmp.add_argument("fronts", nargs="*", type=Path, metavar="RUN_OR_CSV",
                     help="run directories, pareto CSV files (or files of numbers without a header, columns f1…fk), "
                          "or directories of run directories (groups)")
    add_sense_flags(cmp)
    cmp.add_argument("--reference", metavar="V,V,…", type=reference_point,
                     help="a fixed hypervolume reference point in the objectives' units (finite numbers): the "
                          "hypervolume is then the raw values' (with --bounds: normalised like the fronts)")
    cmp.add_argument("--bounds", metavar="IDEAL:NADIR",
                     help="fixed normalisation: the ideal and the nadir in the objectives' units "
                          "(e.g. 15,1.5:25,4), a run directory (its problem.hypervolume_bounds), a front file "
                          "(its best and worst values), or 'union' for the union's even where the runs record "
                          "bounds")
    cmp.add_argument("--reference-set", type=Path, metavar="FILE",
                     help="a known or best-known front to measure IGD+ and eps+ to (default: the union's "
                          "non-dominated points)")
    cmp.add_argument("--alpha", type=probability, default=0.05, metavar="A",
                     help="significance level of the rank-sum test between groups (default 0.05)")
    cmp.add_argument("--json", action="store_true", help="print the results as one JSON object")
    cmp.add_argument("--csv", type=Path, metavar="FILE", help="also write the per-front table as CSV")
    cmp.add_argument("--baseline", metavar="LABEL", help="front or group the others are judged against")
    cmp.add_argument("--fail-if-worse", type=percentage, metavar="PCT",
                     help="with --baseline: exit 1 if a front's (group median) hypervolume is more than PCT %% worse "
                          "(0 to 100)")
    cmp.add_argument("--allow-partial", action="store_true",
                     help="compare runs that were interrupted or have no run.json")
    cmp.add_argument("--group-by", metavar="KEY",
                     help="split a sweep directory into groups by one override of its case names, e.g. pop_size")

    sw = sub.add_parser("sweep", help="a grid of overrides × seeds, one run directory per case, a summary table",
                        description="Run every case of a sweep file (base config, grid or list of overrides, seeds). "
                                    "Every case is validated before any runs (a bad one: one line, exit 2). A failing "
                                    "case, or one whose worker process died, is recorded and the others go on. "
                                    "Ctrl-C or SIGTERM stops the workers, writes summary.csv with the unfinished "
                                    "cases marked and exits 130. Running again skips finished cases and resumes "
                                    "unfinished ones from their checkpoints; a case directory holding anything else is "
                                    "refused, never deleted. Writes summary.csv.")
    sw.add_argument("sweep_file", type=Path, metavar="SWEEP.yaml", help="e.g. configs/sweeps/qtt_seeds.yaml")
    sw.add_argument("--out", type=Path, metavar="DIR", help="sweep directory (default results/sweeps/<name>)")
    sw.add_argument("--executor", choices=["local", "dask"], default="local",
                    help="local process pool (default) or Dask distributed")
    sw.add_argument("--workers", type=int, metavar="N",
                    help="processes of the local pool, or Dask workers of a LocalCluster (default: one per core this "
                         "process may use); the cores are shared out as model threads among the workers")
    sw.add_argument("--scheduler", metavar="ADDR",
                    help="with --executor dask: an existing scheduler, e.g. tcp://10.0.0.5:8786 (default: start a "
                         "LocalCluster)")
    sw.add_argument("--quiet", action="store_true", help="no progress lines")

    pl = sub.add_parser("plot", help="Pareto front, parallel coordinates and convergence figures of runs",
                        description="Figures of run directories or front CSVs: the fronts overlaid (pareto.png), the "
                                    "design variables of each run's front (parallel_<run>.png) and the hypervolume "
                                    "against evaluations of each run (convergence.png, its data in "
                                    "convergence.csv), on one normalisation when the runs share their "
                                    "problem.hypervolume_bounds. Written to a new directory; never into a run's.")
    pl.add_argument("runs", nargs="*", type=Path, metavar="RUN_OR_CSV",
                    help="run directories or pareto CSV files (as compare takes them)")
    add_sense_flags(pl)
    pl.add_argument("--out", type=Path, metavar="DIR",
                    help="where the figures go (default: a new results/plots/plot-<time>)")
    pl.add_argument("--x", choices=["evaluations", "generations"], default="evaluations",
                    help="the convergence figure's budget axis (default evaluations: runs of other population "
                         "sizes on a common budget)")
    pl.add_argument("--format", type=figure_formats, default=("png",), metavar="png,svg,pdf",
                    help="figure formats, separated by commas (default png)")
    pl.add_argument("--allow-partial", action="store_true", help="plot runs that were interrupted")

    sh = sub.add_parser("show", help="draw one design of a mechanism in 3-D (a PNG)",
                        description="Draw the mechanism of one design at one operating point as a 3-D figure: its "
                                    "joints, its members (legs, cables, actuators) coloured by the value the model "
                                    "gives them there (leg force, cable tension, actuator input) and its bodies "
                                    "(base, platform, panel, cabin, towers), every coordinate from the model's own "
                                    "kinematics. The report of a run (optim report) holds the same drawing as an "
                                    "interactive figure.")
    add_config(sh)
    add_design(sh, "default: the config's reference_design")
    sh.add_argument("--operating-point", metavar="NAME=VALUE,…",
                    help="where to draw it, any of the problem's operating-point coordinates by name in their "
                         "units, the others at their defaults (qtt, qtt_section: x_mm, y_mm, z_mm, rot_z_deg, "
                         "rot_y_deg, rot_x_deg, elevation_deg, default the zero pose at the middle elevation; "
                         "fast_cable: Za_deg, Az_deg; fast_reflector: theta_deg; gbt: the pose, default the first "
                         "configuration); `optim describe` lists them")
    sh.add_argument("--out", type=Path, metavar="FILE.png",
                    help="the figure to write, .png, .svg or .pdf (replaced if it exists); default a new "
                         "results/<config name>/show-<time>.png, never an existing file")

    pk = sub.add_parser("pick", help="choose one design of a run's front and write it as design.yaml",
                        description="Choose one design of a run's front: the knee (nearest to the ideal point of "
                                    "the front normalised per objective), Deb's pseudo-weights, limits on any "
                                    "column, or a row. Only feasible rows are considered, in the objectives' own "
                                    "senses. Writes a design file (variables by name with units, objectives, "
                                    "constraints, the run and the rule) that evaluate, analyze, report and "
                                    "design_from accept. A tie or an empty selection is an error (exit 2).")
    pk.add_argument("run", type=Path, metavar="RUN", help="a completed run directory, e.g. results/qtt/run-…")
    pk.add_argument("--knee", action="store_true",
                    help="the compromise design: nearest to the ideal point of the normalised front (default rule)")
    pk.add_argument("--weights", metavar="NAME=W,…",
                    help="the design whose pseudo-weights are nearest to these (unnamed objectives weigh 0), "
                         "e.g. max_leg_force_kN=0.7,max_condition_number=0.3")
    pk.add_argument("--limit", metavar="NAME<=V,…",
                    help="only designs meeting every limit (NAME<=V or NAME>=V on any column of pareto.csv); "
                         "among them the best of the one objective left unlimited, else the knee (or --weights)")
    pk.add_argument("--row", type=int, metavar="N", help="row N of pareto.csv (0 = first data row)")
    pk.add_argument("--out", type=Path, default=Path("design.yaml"), metavar="FILE",
                    help="the design file to write (default design.yaml; replaced if it exists)")

    rp = sub.add_parser("report", help="one self-contained, interactive HTML report of a run or a sweep",
                        description="Write report.html: the front (hover a point for its variables and "
                                    "objectives with units), parallel coordinates, convergence, the run's metadata "
                                    "and, for the design of --design, the problem's own analysis. A sweep "
                                    "directory gives its cases' comparison table and their fronts overlaid. The "
                                    "page works offline (the plotting library is embedded) and every figure is "
                                    "also written as a PNG beside it.")
    rp.add_argument("run", type=Path, metavar="RUN_OR_SWEEP",
                    help="a completed run directory, or a sweep directory (holding summary.csv)")
    rp.add_argument("--design", type=Path, metavar="FILE",
                    help="a design file of `optim pick`: highlighted on the front and analysed (default: the knee)")
    rp.add_argument("--out", type=Path, metavar="DIR",
                    help="where report.html and its PNGs go (default RUN/report; its files are replaced)")

    be = sub.add_parser("bench", help="evaluation speed against its baselines, as ratios (BENCHMARKS.md)",
                        description="Measure the batch evaluation of each problem against a per-design, per-pose "
                                    "Python loop and against the compiled model alone, every ratio the median of "
                                    "alternating pairs with its range, and the load average before and after (a "
                                    "warning when another process holds a core). With no PROBLEM (or qtt) also: "
                                    "the robust evaluation; the default run as whole processes against NSGA-II on "
                                    "the numpy peer (wall and CPU time, the first generation, run.json's split, "
                                    "threads against one, and with the other core busy); the solvers; time per "
                                    "design-pose and peak memory as poses and population grow; the packaged "
                                    "sweep with 1 and 2 workers beside the machine's own 2-process scaling "
                                    "(about 6 minutes on two cores).")
    be.add_argument("problem", nargs="?", metavar="PROBLEM", help="one registered problem (default: all)")
    be.add_argument("--quick", action="store_true", help="only the per-problem comparisons")

    sub.add_parser("list", help="the registered problems and the example configs")
    ini = sub.add_parser("init", help="copy the example configs and sweep files into a new directory to edit",
                         description="Copy every example config that ships with the package (optim list) into DIR "
                                     "and the sweep files into DIR/sweeps; DIR must be new or empty, nothing is "
                                     "overwritten. Then e.g. `optim run DIR/qtt.yaml`.")
    ini.add_argument("dir", nargs="?", type=Path, default=Path("optim-examples"), metavar="DIR",
                     help="where the copies go (created; default optim-examples)")
    chk = sub.add_parser("check", help="check that a problem keeps the contract (run it on a model of your own)",
                         description="Check a problem before a long run: its declarations, its point function "
                                     "against its inputs, batch against one-by-one evaluation, and the NLP's "
                                     "symbolic terms against the numeric values (docs/design.md §3). Exit 0 when "
                                     "every check passes, 2 with a one-line message naming what to fix.")
    chk.add_argument("target", metavar="PROBLEM_OR_CONFIG",
                     help="a registered name, a 'module:Class' path, or a YAML config (checked with its parameters)")
    desc = sub.add_parser("describe", help="a problem's variables, objectives, constraints, parameters and "
                                           "capabilities",
                          description="Everything a problem declares: its variables with units and default bounds, "
                                      "its objectives (sense, unit, smooth form for the gradient solvers), its "
                                      "constraints (on or off by default), its parameters with their defaults, and "
                                      "which solvers and commands it supports.")
    desc.add_argument("target", metavar="PROBLEM_OR_CONFIG",
                      help="a registered name (optim list), a 'module:Class' path, or a YAML config whose problem "
                           "is described with the config's parameters")
    sch = sub.add_parser("schema", help="the JSON Schema of a config (or a sweep file), for editors to validate and "
                                        "complete YAML",
                         description="Print the JSON Schema (draft 2020-12) of a run config, generated from the same\n"
                                     "pydantic models `run` validates with: unknown keys are refused, and\n"
                                     "problem.parameters is checked against the parameters of the problem that\n"
                                     "problem.name names (any mapping for a 'module:Class' problem). For\n"
                                     "yaml-language-server (the YAML extension of VS Code, Neovim, Helix, Emacs)\n"
                                     "write it to a file and make this the first line of a config:\n\n"
                                     "  # yaml-language-server: $schema=optim-config.schema.json\n\n"
                                     "(a path relative to the config, or a URL); the editor then validates and\n"
                                     "completes it. What needs the problem built (variable names, reference\n"
                                     "directions against the objectives) is for `optim check CONFIG`.",
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    sch.add_argument("--sweep", action="store_true",
                     help="the schema of a sweep file (optim sweep) instead of a run config's")
    sch.add_argument("--out", type=Path, metavar="FILE",
                     help="write the schema to FILE (replaced if it exists) instead of printing it, e.g. "
                          "optim-config.schema.json")
    new = sub.add_parser("new", help="write a working problem of your own to start from: NAME.py, NAME.yaml, "
                                     "test_NAME.py",
                         description="Write a ModelProblem module NAME.py (one variable, one objective, one "
                                     "constraint: a counterweight arm of least mass at an allowable bending "
                                     "stress), with a comment at each method of the contract; its config "
                                     "NAME.yaml, which runs with nsga2 as written and with nlp and hybrid by "
                                     "--set 'algorithm={name: nlp}'; and test_NAME.py, pytest tests of the "
                                     "reference design against the model's closed form and of the contract "
                                     "checks. Then: cd DIR && optim check NAME.yaml && optim run NAME.yaml.")
    new.add_argument("name", metavar="NAME",
                     help="the problem's name, a Python identifier that no installed module has (it names the "
                          "module NAME.py; the class is NAME in CamelCase with Problem appended)")
    new.add_argument("--out", type=Path, metavar="DIR",
                     help="the directory to write into, new or empty (default ./NAME); nothing is overwritten")
    return parser


# ------------------------------------------------------------------------------------------------
