"""Reading YAML, bounded: a hostile config, sweep file or ``--set`` value gets one line, within a second and a
few megabytes (docs/design.md §2).

Regular files only (a FIFO would block, ``/dev/zero`` never ends), at most :data:`MAX_CONFIG_BYTES`;
libyaml's C parser where PyYAML has it, under a composer that builds the node tree without recursion
and refuses deep nesting, alias bombs, complex keys and huge integers with the line and column; YAML
1.2 floats (``1e-9``) and no duplicate keys. Every problem is a :class:`~optim.errors.ConfigError`.
"""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path
from typing import Any

import yaml

from optim.errors import ConfigError, key_text, shown
from optim.os_errors import describe_os_error

#: the largest config or sweep file read [bytes]; the environment variable below sets another
MAX_CONFIG_BYTES = 262_144  # 256 KiB: the examples are 2–4 kB; the worst 256 KiB of YAML parses in under 1 s and 60 MB
MAX_BYTES_VARIABLE = "OPTIM_MAX_CONFIG_BYTES"
#: the deepest nesting of lists and mappings (the example configs nest 5 deep; Python's recursion in
#: copy, pydantic and repr is far beyond it)
MAX_YAML_DEPTH = 64
#: the most values (scalars, lists, mappings) a document may hold with every alias expanded: an alias
#: bomb (``&b1 [*b0, *b0, …]``, each level ×9) is refused here, before anything walks the expanded tree
MAX_YAML_NODES = 1_000_000
#: the longest integer [digits]: Python's int() refuses more (sys.get_int_max_str_digits)
MAX_INTEGER_DIGITS = 4300
#: a malformed YAML text up to this many characters is parsed again by PyYAML's pure-Python parser, whose
#: wording of the error the messages keep ("expected ',' or ']', but got '<scalar>'"); a larger one keeps
#: libyaml's (the pure-Python parser takes about 4 s per MB)
REWORD_CHARACTERS = 131_072


class YAMLLimitError(yaml.MarkedYAMLError):
    """A document beyond a bound of :func:`read_yaml` (nesting, values, a complex key): not malformed, refused."""


def _limit(problem: str, mark: Any) -> YAMLLimitError:
    return YAMLLimitError(None, None, problem, mark)


class _Open:
    """A list or mapping being composed: its node, anchor, the value count at its start, a key awaiting its value."""

    __slots__ = ("anchor", "key", "node", "start")

    def __init__(self, node: yaml.Node, anchor: str | None, start: int) -> None:
        self.node, self.anchor, self.start, self.key = node, anchor, start, None


class _BoundedComposer:
    """PyYAML's composer (events → nodes), iterative and bounded, for the C and the pure-Python parser alike.

    It composes as :class:`yaml.composer.Composer` does (same nodes, same messages), without recursion, and
    refuses in one line, at the line and column where it happens: lists and mappings nested deeper than
    :data:`MAX_YAML_DEPTH`; more than :data:`MAX_YAML_NODES` values, every alias counted with all the values
    it names each time it is used; a list or mapping as a mapping key (a "complex key", which no config has
    and Python cannot hash); an alias used inside the value it names (a structure containing itself).
    """

    def get_single_node(self) -> yaml.Node | None:
        self.get_event()  # type: ignore[attr-defined]  # the stream's start
        document = None
        if not self.check_event(yaml.StreamEndEvent):  # type: ignore[attr-defined]
            document = self._compose_document()
        if not self.check_event(yaml.StreamEndEvent):  # type: ignore[attr-defined]
            event = self.get_event()  # type: ignore[attr-defined]
            raise yaml.composer.ComposerError("expected a single document in the stream", document.start_mark,
                                              "but found another document", event.start_mark)
        self.get_event()  # type: ignore[attr-defined]
        return document

    def _compose_document(self) -> yaml.Node:  # noqa: C901 - one loop over the event kinds
        self.get_event()  # type: ignore[attr-defined]  # the document's start
        anchors: dict[str, yaml.Node] = {}
        sizes: dict[str, int] = {}  # values under each complete anchored node, aliases expanded
        stack: list[_Open] = []
        count = 0
        root: yaml.Node | None = None
        while root is None:
            event = self.get_event()  # type: ignore[attr-defined]
            if isinstance(event, yaml.SequenceEndEvent | yaml.MappingEndEvent):
                done = stack.pop()
                done.node.end_mark = event.end_mark
                if done.anchor is not None:
                    sizes[done.anchor] = count - done.start
                node = done.node
            elif isinstance(event, yaml.AliasEvent):
                if event.anchor not in anchors:
                    raise yaml.composer.ComposerError(None, None, f"found undefined alias {shown(event.anchor)}",
                                                      event.start_mark)
                if event.anchor not in sizes:
                    raise _limit(f"got the alias *{key_text(event.anchor)} inside the value it names, expected an "
                                 "alias to a value defined before it (a value cannot contain itself)", event.start_mark)
                node = anchors[event.anchor]
                count += sizes[event.anchor]
            else:
                anchor = event.anchor
                if anchor is not None and anchor in anchors:
                    first = anchors[anchor].start_mark
                    raise yaml.composer.ComposerError(None, None, f"found duplicate anchor {shown(anchor)} (first at "
                                                      f"line {first.line + 1}, column {first.column + 1})",
                                                      event.start_mark)
                count += 1
                if isinstance(event, yaml.ScalarEvent):
                    tag = event.tag
                    if tag is None or tag == "!":
                        tag = self.resolve(yaml.ScalarNode, event.value, event.implicit)  # type: ignore[attr-defined]
                    node = yaml.ScalarNode(tag, event.value, event.start_mark, event.end_mark, style=event.style)
                    if anchor is not None:
                        anchors[anchor], sizes[anchor] = node, 1
                else:
                    kind = yaml.SequenceNode if isinstance(event, yaml.SequenceStartEvent) else yaml.MappingNode
                    if stack and stack[-1].key is None and isinstance(stack[-1].node, yaml.MappingNode):
                        raise _complex_key(kind, event.start_mark)
                    if len(stack) >= MAX_YAML_DEPTH:
                        raise _limit(f"got lists and mappings nested more than {MAX_YAML_DEPTH} deep, expected at "
                                     f"most {MAX_YAML_DEPTH} levels", event.start_mark)
                    tag = event.tag
                    if tag is None or tag == "!":
                        tag = self.resolve(kind, None, event.implicit)  # type: ignore[attr-defined]
                    opened = kind(tag, [], event.start_mark, None, flow_style=event.flow_style)
                    if anchor is not None:
                        anchors[anchor] = opened
                    stack.append(_Open(opened, anchor, count - 1))
            if count > MAX_YAML_NODES:
                raise _limit(f"got more than {MAX_YAML_NODES} values with every alias expanded, expected at most "
                             f"{MAX_YAML_NODES} (each use of an alias counts all the values it names)",
                             event.start_mark)
            if isinstance(event, yaml.SequenceStartEvent | yaml.MappingStartEvent):
                continue
            if not stack:
                root = node
            elif isinstance(stack[-1].node, yaml.SequenceNode):
                stack[-1].node.value.append(node)
            elif stack[-1].key is None:
                if not isinstance(node, yaml.ScalarNode):  # an alias of a list or mapping as a key
                    raise _complex_key(type(node), event.start_mark)
                stack[-1].key = node
            else:
                stack[-1].node.value.append((stack[-1].key, node))
                stack[-1].key = None
        self.get_event()  # type: ignore[attr-defined]  # the document's end
        return root


def _complex_key(kind: type, mark: Any) -> YAMLLimitError:
    what = "a list" if kind is yaml.SequenceNode else "a mapping"
    return _limit(f"got {what} as a mapping key, expected a key that is a name or a number", mark)


def _mapping_without_duplicates(loader: Any, node: yaml.MappingNode, deep: bool = False):
    seen: dict[Any, Any] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"key '{key_text(key)}' appears twice in one mapping (the second would win silently)",
                key_node.start_mark)
        seen[key] = True
    return loader.construct_mapping(node, deep=deep)


def _bounded_int(loader: Any, node: yaml.ScalarNode) -> int:
    digits = len(node.value.replace("_", "").lstrip("+-"))
    if digits > MAX_INTEGER_DIGITS:
        raise _limit(f"got an integer of {digits} digits, expected at most {MAX_INTEGER_DIGITS}", node.start_mark)
    return yaml.constructor.SafeConstructor.construct_yaml_int(loader, node)


#: YAML 1.2 floats (``1e-9``, not only ``1.0e-9``), with a digit before the exponent (``+e5`` is text, not a
#: float that float() refuses), in linear time on a long run of digits (``[0-9_]*\.?[0-9]*`` backtracks)
_FLOAT_1_2 = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$")


def _configured(loader: type) -> type:
    """``loader`` with the config's float resolver, no duplicate keys and no integers Python cannot read."""
    loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_1_2, list("-+0123456789."))
    loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_duplicates)
    loader.add_constructor("tag:yaml.org,2002:int", _bounded_int)
    return loader


@_configured
class PythonConfigLoader(_BoundedComposer, yaml.SafeLoader):
    """:class:`ConfigLoader` on PyYAML's pure-Python parser (whose error messages the corpus pins)."""


#: PyYAML's safe loader on libyaml's C parser where PyYAML has it, configured (:func:`_configured`) and bounded
ConfigLoader = _configured(type("ConfigLoader", (_BoundedComposer, yaml.CSafeLoader), {})) \
    if hasattr(yaml, "CSafeLoader") else PythonConfigLoader


def max_config_bytes() -> int:
    """The size limit of a config or sweep file [bytes]: :data:`MAX_CONFIG_BYTES`, or ``OPTIM_MAX_CONFIG_BYTES``."""
    text = os.environ.get(MAX_BYTES_VARIABLE, "").strip()
    if not text:
        return MAX_CONFIG_BYTES
    if not re.fullmatch(r"[0-9]{1,15}", text) or int(text) < 1:
        raise ConfigError(f"{MAX_BYTES_VARIABLE}: got {shown(text)}, expected a whole number of bytes ≥ 1, "
                          f"e.g. {MAX_CONFIG_BYTES}")
    return int(text)


def _too_large(size: str, limit: int, what: str) -> str:
    return f"got {size} bytes, expected a {what} of at most {limit} bytes ({MAX_BYTES_VARIABLE} sets the limit)"


def read_yaml(text: str) -> Any:
    """Parse config YAML given as text (a ``--set`` value, a config already read), bounded as
    :func:`read_yaml_file` is: at most :func:`max_config_bytes` long, and the bounds of :class:`_BoundedComposer`.

    Raises
    ------
    yaml.YAMLError
        Malformed YAML, worded by PyYAML's pure-Python parser for a text of up to :data:`REWORD_CHARACTERS`
        characters; :class:`YAMLLimitError` for a text beyond a bound (:func:`yaml_problem` words either).
    """
    limit = max_config_bytes()
    if len(text) > limit or (4 * len(text) > limit and len(text.encode("utf-8", "surrogatepass")) > limit):
        size = len(text.encode("utf-8", "surrogatepass"))
        raise _limit(_too_large(str(size), limit, "YAML text"), None)
    try:
        return yaml.load(text, Loader=ConfigLoader)  # noqa: S506 - ConfigLoader is a SafeLoader
    except YAMLLimitError:
        raise
    except yaml.YAMLError as exc:
        if ConfigLoader is PythonConfigLoader or len(text) > REWORD_CHARACTERS:
            raise
        try:
            yaml.load(text, Loader=PythonConfigLoader)  # noqa: S506 - a SafeLoader, only for its wording
        except yaml.YAMLError as worded:
            raise worded from None
        raise exc from None


#: what a path that is not a regular file is, by its mode
_FILE_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a named pipe (FIFO)"),
               (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def _kind_of(mode: int) -> str | None:
    """None for a regular file, else what it is (``a directory``, ``a named pipe (FIFO)`` …)."""
    return None if stat.S_ISREG(mode) else next((t for test, t in _FILE_KINDS if test(mode)), "not a regular file")


def read_yaml_file(path: str | Path, what: str = "config") -> Any:
    """Read and parse a YAML file a user gave — a config, a sweep file — bounded in time and memory.

    Only a regular file is read (a directory, a FIFO, a device or a socket is refused without being
    opened for reading, so that a FIFO cannot block), of at most :func:`max_config_bytes` bytes (256 KiB;
    ``OPTIM_MAX_CONFIG_BYTES`` sets another), as UTF-8, by libyaml's C parser where PyYAML has it, with the
    bounds of :func:`read_yaml` (nesting, values with aliases expanded, complex keys) and the config
    loader's rules (YAML 1.2 floats, no duplicate keys, no tags but YAML's own).

    ``path`` is named as given in every message; ``what`` says what the file is (``"config"``: ``<path>:
    no such config file``, ``<path>: is a directory, expected a YAML config file``; ``"sweep"`` likewise).
    Returns the document (None for an empty file: the caller checks its shape). Raises a ConfigError of
    one line naming the file: no such file, not a regular file, too large (``got N bytes, expected a …
    file of at most M bytes``), not UTF-8, ``malformed YAML: line L, column C: …``, or ``line L, column C:
    got …, expected …`` for a bound.
    """
    path = Path(path)
    text = _read_text(path, what)
    try:
        return read_yaml(text)
    except YAMLLimitError as exc:
        raise ConfigError(f"{path}: {yaml_problem(exc)}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: malformed YAML: {yaml_problem(exc)}") from None


def _read_text(path: Path, what: str) -> str:
    """The text of a regular file of at most :func:`max_config_bytes` bytes (see :func:`read_yaml_file`)."""
    limit = max_config_bytes()
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such {what} file") from None
    except OSError as exc:
        raise ConfigError(describe_os_error(exc)) from None
    kind = _kind_of(info.st_mode)
    if kind is not None:
        raise ConfigError(f"{path}: is {kind}, expected a {'' if kind == 'a directory' else 'regular '}YAML {what} "
                          "file")
    if info.st_size > limit:
        raise ConfigError(f"{path}: {_too_large(str(info.st_size), limit, f'{what} file')}")
    try:
        # O_NONBLOCK: should the path have become a FIFO since the stat, opening it does not wait for a writer
        handle = os.fdopen(os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)),
                           "rb")
    except OSError as exc:
        raise ConfigError(describe_os_error(exc)) from None
    with handle:
        kind = _kind_of(os.fstat(handle.fileno()).st_mode)
        if kind is not None:
            raise ConfigError(f"{path}: is {kind}, expected a regular YAML {what} file")
        try:
            data = handle.read(limit + 1)  # a file that grew, or one of /proc that says it is empty
        except OSError as exc:
            exc.filename = exc.filename or str(path)
            raise ConfigError(describe_os_error(exc)) from None
    if len(data) > limit:
        raise ConfigError(f"{path}: {_too_large(f'more than {limit}', limit, f'{what} file')}")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not a text file, expected YAML") from None


def yaml_problem(exc: yaml.YAMLError) -> str:
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    context, context_mark = getattr(exc, "context", None), getattr(exc, "context_mark", None)
    # PyYAML's context matters where the problem alone says nothing useful: the end of the file
    # reached inside an unclosed construct (say where it opened), or a "but found …" with no "expected"
    if context and context_mark is not None and str(problem).startswith("found unexpected end of stream"):
        problem = f"{problem} {context} that starts at line {context_mark.line + 1}, column {context_mark.column + 1}"
    elif context and context.startswith("expected") and str(problem).startswith("but "):
        problem = f"{context}, {problem}"
    problem = str(problem)
    if len(problem) > 200:  # a tag or anchor of a megabyte, repeated by PyYAML
        problem = problem[:197] + "..."
    if mark is not None:
        return f"line {mark.line + 1}, column {mark.column + 1}: {problem}"
    return problem


