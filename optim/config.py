"""Run configuration: YAML → typed, validated objects.

A config has three sections (README.md, "Configs"):

``problem``
    ``name`` (a registered short name or ``module:Class``), ``parameters`` (the problem's fixed
    parameters, validated by the problem's own ``Parameters`` model), ``variables`` (bounds
    overrides, ``name: [lower, upper]``), ``objectives`` (the active ones, by name),
    ``constraints`` (``name: true|false`` to switch one on or off) and ``reference_design``
    (a published design to compare against).
``algorithm``
    The solver and its settings (NSGA-II: population, termination, seed, operators).
``output``
    Where the run directory goes and how often progress is printed.

Overrides (``--set a.b=value``, value parsed as YAML) are applied to the raw mapping before
validation, so an override is checked exactly like the file. Every error is an
:class:`~optim.errors.ConfigError` whose one-line message names the file (or the ``--set``
argument), the key path, the value and what was expected, with "did you mean" for a misspelt key.
"""

from __future__ import annotations

import copy
import math
import re
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    Strict,
    ValidationError,
    field_validator,
    model_validator,
)

from optim.errors import ConfigError, did_you_mean, key_text, one_of


class StrictModel(BaseModel):
    """Base of every config model: unknown keys and NaN/inf are errors.

    Numbers are declared :data:`Int` / :data:`Float` (strict): pydantic's lax mode would read a YAML
    ``true`` as 1 and a quoted ``"3"`` as 3.
    """

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


#: a number that must be given as one: true/false and strings are refused (ints are fine for floats)
Float = Annotated[float, Strict()]
#: an integer that must be given as one
Int = Annotated[int, Strict()]
#: true or false, not 1 or "yes"
Bool = Annotated[bool, Strict()]


def _check_bounds(value: tuple[float, float]) -> tuple[float, float]:
    lower, upper = value
    if not lower < upper:
        raise ValueError("expected [lower, upper] with lower < upper")
    return value


def _check_range(value: tuple[float, float]) -> tuple[float, float]:
    lower, upper = value
    if not lower <= upper:
        raise ValueError("expected [lower, upper] with lower ≤ upper")
    return value


#: variable bounds ``[lower, upper]``, strictly increasing
Bounds = Annotated[tuple[Float, Float], AfterValidator(_check_bounds)]
#: a closed interval ``[lower, upper]``; equal ends hold the quantity fixed
Range = Annotated[tuple[Float, Float], AfterValidator(_check_range)]


class ProblemSection(StrictModel):
    """``problem:`` — which model, its fixed parameters, bounds, active objectives/constraints."""

    name: str = Field(description="registered problem name (see `optim list`) or 'module:Class'")
    parameters: dict[str, Any] = Field(default_factory=dict)
    variables: dict[str, Bounds] = Field(default_factory=dict)
    objectives: list[str] | None = None
    constraints: dict[str, Bool] = Field(default_factory=dict)
    reference_design: dict[str, Float] | None = None

    @field_validator("objectives")
    @classmethod
    def _objectives_non_empty(cls, value: list[str] | None) -> list[str] | None:
        if value is not None and not value:
            raise ValueError("expected at least one objective")
        if value is not None and len(set(value)) != len(value):
            twice = next(v for v in value if value.count(v) > 1)
            raise ValueError(f"expected each objective once; '{twice}' is listed twice")
        return value


class Termination(StrictModel):
    """Stop after ``n_gen`` generations or ``n_eval`` evaluations (exactly one)."""

    n_gen: Int | None = Field(default=None, ge=1)
    n_eval: Int | None = Field(default=None, ge=1)

    @model_validator(mode="after")
    def _exactly_one(self) -> Termination:
        if (self.n_gen is None) == (self.n_eval is None):
            raise ValueError("expected exactly one of 'n_gen' or 'n_eval'")
        return self


class SBXCrossover(StrictModel):
    """Simulated binary crossover; defaults are pymoo's NSGA-II defaults."""

    prob: Float = Field(default=0.9, ge=0.0, le=1.0, description="probability that a mating crosses over")
    prob_var: Float = Field(default=0.5, ge=0.0, le=1.0, description="probability per variable")
    eta: Float = Field(default=15.0, gt=0.0, description="distribution index")


class PolynomialMutation(StrictModel):
    """Polynomial mutation; defaults are pymoo's NSGA-II defaults."""

    prob: Float = Field(default=0.9, ge=0.0, le=1.0, description="probability that an offspring mutates")
    prob_var: Float | None = Field(default=None, ge=0.0, le=1.0,
                                   description="probability per variable; null = min(0.5, 1/n_var)")
    eta: Float = Field(default=20.0, gt=0.0, description="distribution index")


class NSGA2Options(StrictModel):
    """NSGA-II's settings (shared by ``nsga2`` and ``hybrid``)."""

    pop_size: Int = Field(default=100, ge=4)
    n_offsprings: Int | None = Field(default=None, ge=1)
    termination: Termination = Field(default_factory=lambda: Termination(n_gen=100))
    seed: Int = Field(default=1, ge=0)
    crossover: SBXCrossover = Field(default_factory=SBXCrossover)
    mutation: PolynomialMutation = Field(default_factory=PolynomialMutation)
    eliminate_duplicates: Bool = True
    checkpoint_every: Int = Field(default=10, ge=0, description="generations between checkpoints; 0 = none")


class NSGA2Settings(NSGA2Options):
    """``algorithm: {name: nsga2, …}`` — pymoo's NSGA-II (Deb et al. 2002)."""

    name: Literal["nsga2"]


IpoptOption = Union[bool, Int, Float, str]  # noqa: UP007


class IpoptSettings(StrictModel):
    """IPOPT (Wächter & Biegler 2006) through ``casadi.nlpsol``, with exact CasADi derivatives."""

    tol: Float = Field(default=1e-8, gt=0, description="IPOPT's convergence tolerance")
    max_iter: Int = Field(default=500, ge=1)
    feasibility_margin: Float = Field(
        default=1e-7, ge=0,
        description="each constraint g ≤ 0 is imposed as g ≤ −margin, so that IPOPT's solution is "
                    "feasible when re-evaluated numerically",
    )
    options: dict[str, IpoptOption] = Field(
        default_factory=dict,
        description="further IPOPT options passed through, e.g. {hessian_approximation: limited-memory}",
    )


class NLPSettings(IpoptSettings):
    """``algorithm: {name: nlp, …}`` — the ε-constraint method (Haimes et al. 1971; Miettinen 1999 §4.1).

    Minimise ``primary_objective`` subject to every other objective ≤ ε, for ``n_levels`` values of
    ε spread between that objective's individual optimum and the nadir of the individual optima.
    """

    name: Literal["nlp"]
    primary_objective: str | None = Field(default=None, description="the objective minimised; default the first")
    n_levels: Int = Field(default=20, ge=2, le=1000, description="ε levels per constrained objective")
    multistart: Int = Field(default=0, ge=0, le=1000,
                            description="extra Latin-hypercube starting points for each individual optimum")
    seed: Int = Field(default=1, ge=0, description="seed of the Latin-hypercube sample")


class HybridSettings(NSGA2Options):
    """``algorithm: {name: hybrid, …}`` — NSGA-II, then every front point polished by IPOPT."""

    name: Literal["hybrid"]
    polish: IpoptSettings = Field(default_factory=IpoptSettings)


AlgorithmSettings = Annotated[Union[NSGA2Settings, NLPSettings, HybridSettings], Field(discriminator="name")]  # noqa: UP007


class OutputSection(StrictModel):
    """``output:`` — where run directories go and how chatty the run is."""

    root: str = "results"
    name: str | None = Field(default=None, description="sub-directory of root; default the config's stem")
    progress_every: Int = Field(default=10, ge=1, description="print progress every N generations")


class Config(StrictModel):
    """A whole run configuration."""

    problem: ProblemSection
    algorithm: AlgorithmSettings
    output: OutputSection = Field(default_factory=OutputSection)


@dataclass
class LoadedConfig:
    """A validated config together with where it came from."""

    config: Config
    path: Path
    raw: dict[str, Any]
    overrides: list[str] = field(default_factory=list)
    problem: Any = None  #: the validated Problem instance (optim.problem.Problem)

    @property
    def run_name(self) -> str:
        return self.config.output.name or self.path.stem


# --------------------------------------------------------------------------------------------
# Overrides


def apply_overrides(raw: dict[str, Any], overrides: list[str], path: Path | str = "<config>") -> dict[str, Any]:
    """Return a copy of ``raw`` with each ``a.b.c=value`` applied (value parsed as YAML)."""
    result = copy.deepcopy(raw)
    for item in overrides:
        if "=" not in item:
            raise ConfigError(f"--set {item}: expected KEY.PATH=VALUE, e.g. algorithm.pop_size=50")
        key, text = item.split("=", 1)
        parts = key.strip().split(".")
        if not all(parts):
            raise ConfigError(f"--set {item}: '{key}' is not a key path like algorithm.pop_size")
        try:
            value = read_yaml(text) if text.strip() else None
        except yaml.YAMLError as exc:
            raise ConfigError(f"--set {item}: value '{text}' is not valid YAML ({_yaml_problem(exc)})") from None
        node: Any = result
        for depth, part in enumerate(parts[:-1]):
            child = node.get(part) if isinstance(node, dict) else None
            if child is None and isinstance(node, dict):
                child = node[part] = {}
            if not isinstance(child, dict):
                where = ".".join(parts[: depth + 1])
                raise ConfigError(f"--set {item} (on {path}): '{where}' is {child!r}, not a section with keys")
            node = child
        node[parts[-1]] = value
    return result


# --------------------------------------------------------------------------------------------
# Loading


def load_config(path: str | Path, overrides: list[str] | None = None) -> LoadedConfig:
    """Read, override and validate a config file, including the problem's own parameters.

    Raises
    ------
    ConfigError
        With a one-line message: file, key path, value, expectation.
    """
    path = Path(path)
    overrides = list(overrides or [])
    if not path.exists():
        raise ConfigError(f"{path}: no such config file")
    if path.is_dir():
        raise ConfigError(f"{path}: is a directory, expected a YAML config file")
    try:
        raw = read_yaml(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: malformed YAML: {_yaml_problem(exc)}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not a text file, expected YAML") from None
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: top level is a {type(raw).__name__}, expected a mapping with "
                          "'problem' and 'algorithm'")
    merged = apply_overrides(raw, overrides, path)
    try:
        config = Config.model_validate(merged)
    except ValidationError as exc:
        raise ConfigError(describe_validation_error(exc, Config, path, overrides, merged)) from None
    loaded = LoadedConfig(config=config, path=path, raw=merged, overrides=overrides)
    # The problem validates its own section; imported here to keep config free of model imports.
    from optim.registry import build_problem

    loaded.problem = build_problem(loaded)  # raises ConfigError on a bad problem section
    from optim.solvers import check_compatible

    check_compatible(loaded)
    return loaded


class ConfigLoader(yaml.SafeLoader):
    """PyYAML's safe loader, with YAML 1.2 floats (``1e-9``, not only ``1.0e-9``) and no duplicate keys."""


ConfigLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)?\.?[0-9]*[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def _mapping_without_duplicates(loader: ConfigLoader, node: yaml.MappingNode, deep: bool = False):
    seen: dict[Any, Any] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"key '{key}' appears twice in one mapping (the second would win silently)",
                key_node.start_mark)
        seen[key] = True
    return loader.construct_mapping(node, deep=deep)


ConfigLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_duplicates)


def read_yaml(text: str) -> Any:
    """Parse config YAML (see :class:`ConfigLoader`)."""
    return yaml.load(text, Loader=ConfigLoader)  # noqa: S506 - ConfigLoader is a SafeLoader


def _yaml_problem(exc: yaml.YAMLError) -> str:
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    context, context_mark = getattr(exc, "context", None), getattr(exc, "context_mark", None)
    # PyYAML's context matters where the problem alone says nothing useful: the end of the file
    # reached inside an unclosed construct (say where it opened), or a "but found …" with no "expected"
    if context and context_mark is not None and str(problem).startswith("found unexpected end of stream"):
        problem = f"{problem} {context} that starts at line {context_mark.line + 1}, column {context_mark.column + 1}"
    elif context and context.startswith("expected") and str(problem).startswith("but "):
        problem = f"{context}, {problem}"
    if mark is not None:
        return f"line {mark.line + 1}, column {mark.column + 1}: {problem}"
    return str(problem)


# --------------------------------------------------------------------------------------------
# Turning pydantic's errors into one line


def describe_validation_error(
    exc: ValidationError,
    model: type[BaseModel],
    path: Path | str,
    overrides: list[str] | None = None,
    raw: Any = None,
    prefix: tuple[str | int, ...] = (),
) -> str:
    """One line for the first error of ``exc`` (and how many more there are)."""
    errors = exc.errors(include_url=False)
    first = errors[0]
    loc = tuple(first["loc"])
    union = [e for e in errors if tuple(e["loc"][:-1]) == loc[:-1] and str(e["loc"][-1]) in SCALAR_LABELS]
    if len(union) > 1 and str(loc[-1]) in SCALAR_LABELS:
        # a value of a scalar union (e.g. an IPOPT option) matched none of its types: one message
        parent = _strip_union_tags(model, loc[:-1])
        keypath = ".".join(key_text(p) for p in (*prefix, *parent))
        labels = list(dict.fromkeys(SCALAR_LABELS[str(e["loc"][-1])] for e in union))
        kinds = ", ".join(labels[:-1]) + " or " + labels[-1]
        rest = len(errors) - len(union)
        more = f" (and {rest} more error{'s' if rest > 1 else ''})" if rest else ""
        return f"{source_of(keypath, path, overrides or [])}: {keypath}: got {_short(first.get('input'))}, " \
               f"expected {kinds}{more}"
    loc_in_model = _strip_union_tags(model, loc)
    keypath = ".".join(key_text(p) for p in (*prefix, *loc_in_model)) or "(top level)"
    kind = first["type"]
    if kind == "extra_forbidden":
        _, parent = _walk(model, loc[:-1])
        allowed = _keys_of(parent)
        what = f"unknown key{did_you_mean(str(loc_in_model[-1]), allowed)}"
        if allowed and not did_you_mean(str(loc_in_model[-1]), allowed):
            what += f" (expected one of: {', '.join(sorted(allowed))})"
    elif kind in ("too_long", "too_short") or (
        kind == "missing" and loc_in_model and isinstance(loc_in_model[-1], int)
    ):
        if kind == "missing":
            keypath, loc = keypath.rsplit(".", 1)[0], loc[:-1]
        given = first.get("input") if kind != "missing" else _lookup(raw, loc_in_model[:-1])
        _, reached = _walk(model, loc)
        lengths = {len(typing.get_args(t)) for t in reached if typing.get_origin(t) is tuple}
        count = lengths.pop() if len(lengths) == 1 else None
        ctx = first.get("ctx", {})
        if count == 2:
            shape = "a list [lower, upper]"
        elif count:
            shape = f"a list of {count} numbers"
        elif kind == "too_short":
            shape = f"a list of at least {ctx.get('min_length')} item{'s' if ctx.get('min_length') != 1 else ''}"
        else:
            shape = f"a list of at most {ctx.get('max_length')} item{'s' if ctx.get('max_length') != 1 else ''}"
        what = f"got {_short(given)}, expected {shape}"
    elif kind == "missing":
        what = "missing required key"
    elif kind in ("union_tag_invalid", "union_tag_not_found"):
        ctx = first.get("ctx", {})
        keypath += f".{str(ctx.get('discriminator', 'name')).strip(chr(39))}"
        tags = _union_tags(model, loc_in_model)
        if kind == "union_tag_not_found":
            what = f"missing required key (expected {expected_choice(tags)})"
        else:
            discriminator = str(ctx.get("discriminator", "name")).strip("'")
            given = (first["input"].get(discriminator) if isinstance(first.get("input"), dict)
                     else ctx.get("tag"))
            tag = str(given)
            what = f"got {_short(given)}, expected {expected_choice(tags)}{did_you_mean(tag, tags)}"
    elif kind == "value_error" and isinstance(first.get("input"), dict):
        what = _expected(first["msg"])  # a whole-section check: the section itself is the value
    else:
        what = f"got {_short(first.get('input'))}, {_expected(first['msg'])}"
    source = source_of(keypath, path, overrides or [])
    more = f" (and {len(errors) - 1} more error{'s' if len(errors) > 2 else ''})" if len(errors) > 1 else ""
    return f"{source}: {keypath}: {what}{more}"


def _lookup(raw: Any, loc: tuple[Any, ...]) -> Any:
    """The raw (pre-validation) value at ``loc``, or None."""
    node = raw
    for step in loc:
        if isinstance(node, dict) and step in node:
            node = node[step]
        elif isinstance(node, list) and isinstance(step, int) and step < len(node):
            node = node[step]
        else:
            return None
    return node


def source_of(keypath: str, path: Path | str, overrides: list[str]) -> str:
    """Who supplied ``keypath``: a ``--set`` of that key (or of a section holding it), else the file.

    A whole-section check (e.g. "exactly one of n_gen or n_eval") fails on the section as the file
    and the overrides inside it made it, so it names both.
    """
    inside = []
    for item in reversed(overrides):
        key = item.split("=", 1)[0].strip()
        if keypath == key or keypath.startswith(key + "."):
            return f"--set {item} (on {path})"
        if key.startswith(keypath + "."):
            inside.append(item)
    if inside:
        return f"{path} with --set {inside[0]}"
    return str(path)


def expected_choice(choices: list[str]) -> str:
    """``'a'`` for one choice, ``one of 'a', 'b' or 'c'`` for several."""
    return one_of(choices) if len(choices) == 1 else f"one of {one_of(choices)}"


def _union_tags(model: type[BaseModel], loc: tuple[Any, ...]) -> list[str]:
    candidates: list[Any] = [model]
    for step in loc:
        candidates = _descend(candidates, step)
    return [t for t in (_tag_of(m) for m in _models_in_list(candidates)) if t]


#: pydantic's labels of the members of a scalar union, in the user's words
SCALAR_LABELS = {"bool": "true/false", "int": "an integer", "float": "a number", "str": "a string"}


def _expected(msg: str) -> str:
    msg = re.sub(r"^Value error, ", "", msg)
    msg = re.sub(r"^Assertion failed, ", "", msg)
    msg = re.sub(r"^Input should be ", "expected ", msg)
    msg = msg.replace("Input should be ", "expected ")
    msg = msg.replace("finite number", "finite number (not NaN or inf)")
    msg = re.sub(r"^expected (greater|less) than", r"expected a number \1 than", msg)
    msg = re.sub(r", unable to (parse|interpret) .*$", "", msg)
    msg = re.sub(r"a valid dictionary or (instance of|object to extract fields from)\b.*$", "a mapping of keys", msg)
    msg = msg.replace("a valid tuple", "a list [lower, upper]")
    return msg[0].lower() + msg[1:] if msg else msg


def _short(value: Any) -> str:
    if value is None or isinstance(value, bool):
        return {None: "null", True: "true", False: "false"}[value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _unwrap(annotation: Any) -> list[Any]:
    """The concrete types an annotation may hold (Optional/Union/Annotated removed)."""
    origin = typing.get_origin(annotation)
    if origin is Annotated:
        return _unwrap(typing.get_args(annotation)[0])
    if origin in (Union, types.UnionType):
        out: list[Any] = []
        for arg in typing.get_args(annotation):
            out.extend(_unwrap(arg))
        return out
    return [annotation]


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    return [a for a in _unwrap(annotation) if isinstance(a, type) and issubclass(a, BaseModel)]


def _strip_union_tags(model: type[BaseModel], loc: tuple[Any, ...]) -> tuple[Any, ...]:
    """Remove the discriminator tags pydantic inserts into ``loc`` (e.g. ``algorithm.nsga2.x``)."""
    return _walk(model, loc)[0]


def _walk(model: type[BaseModel], loc: tuple[Any, ...]) -> tuple[tuple[Any, ...], list[Any]]:
    """Follow ``loc`` through the model: (loc without union tags, the candidate types reached)."""
    out: list[Any] = []
    candidates: list[Any] = [model]
    for step in loc:
        models = [c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)]
        if models and isinstance(step, str) and not any(step in m.model_fields for m in models):
            tagged = [m for m in models if _tag_of(m) == step]
            if tagged:
                candidates = tagged
                continue
        out.append(step)
        candidates = _descend(candidates, step)
    return tuple(out), candidates


#: field names used as discriminators of tagged unions in the config models
DISCRIMINATORS = ("name", "type")


def _tag_of(model: type[BaseModel]) -> str | None:
    for key in DISCRIMINATORS:
        tag_field = model.model_fields.get(key)
        if tag_field is None:
            continue
        args = typing.get_args(tag_field.annotation)
        if typing.get_origin(tag_field.annotation) is Literal and args:
            return args[0]
    return None


def _descend(candidates: list[Any], step: Any) -> list[Any]:
    nxt: list[Any] = []
    for cand in candidates:
        for typ in _unwrap(cand):
            if isinstance(typ, type) and issubclass(typ, BaseModel):
                if isinstance(step, str) and step in typ.model_fields:
                    nxt.extend(_unwrap(typ.model_fields[step].annotation))
            elif typing.get_origin(typ) is dict:
                nxt.extend(_unwrap(typing.get_args(typ)[1]))
            elif typing.get_origin(typ) in (list, tuple):
                args = typing.get_args(typ)
                if args:
                    nxt.extend(_unwrap(args[0]))
    return nxt


def _keys_of(candidates: list[Any]) -> list[str]:
    keys: list[str] = []
    for m in _models_in_list(candidates):
        keys.extend(k for k in m.model_fields if k not in keys)
    return keys


def _models_in_list(candidates: list[Any]) -> list[type[BaseModel]]:
    out: list[type[BaseModel]] = []
    for c in candidates:
        out.extend(_models_in(c))
    return out
