#!/usr/bin/env python3
"""Checks that the modules of each crate use each other in one direction.

Each crate's lib.rs states its layers, lowest first, in a doc-comment block:

    //! Layers, lowest first (...):
    //! 1. `geometry`, `error`
    //! 2. `terrain`
    //! ...

A module may name modules of its own layer or of a lower one, never a higher one. Every module
of the crate root must be in exactly one layer. On top of that, the graph of file modules (every
`.rs` file is a node; `mod.rs` is its folder's own node) must have no circle at any depth:
`a ↔ b` inside `tune/` is refused as well as `model ↔ graph` at the root. A child module that
names an item its parent merely re-exports (`pub use child2::Item`) depends on `child2`, not on
the parent, so a parent that declares and re-exports its children is no circle.

References are read from `use` trees and from inline paths (`crate::a::b`, `super::x`,
`self::x`) of every file, test code included: a test of a lower layer that needs a higher one
belongs in the crate's `tests/`.

Exit status 0 when every crate is in order, 1 with one line per offending reference otherwise.
Run from the repository root: `python3 scripts/check-layers.py [CRATE_DIR...]`.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

DEFAULT_CRATES = ["crates/acs3d-engine", "crates/acs3d-stats", "crates/acs3d"]

LAYER_HEADER = re.compile(r"^//!\s*Layers, lowest first")
LAYER_LINE = re.compile(r"^//!\s*(\d+)\.\s+(.*)$")
MOD_DECL = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;")
INLINE_MOD = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*\{")
PATH_ATTR = re.compile(r'#\[path\s*=\s*"([^"]+)"\]')
USE_START = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?use\s+")
INLINE_PATH = re.compile(r"\b(crate|super|self)((?:::\w+)+)")


def strip_comments_and_strings(text: str) -> str:
    """Blanks out comments and string literals so their braces and paths are not read."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:]) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'r(#*)"', text[i:])
            hashes = m.group(1)
            end = text.find('"' + hashes, i + len(m.group(0)))
            end = n if end < 0 else end + 1 + len(hashes)
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i : j + 1]))
            i = j + 1
        elif c == "'" and re.match(r"'(\\.|[^\\'])'", text[i:]):
            m = re.match(r"'(\\.|[^\\'])'", text[i:])
            out.append(" " * len(m.group(0)))
            i += len(m.group(0))
        else:
            out.append(c)
            i += 1
    return "".join(out)


class Crate:
    def __init__(self, root: Path):
        self.root = root
        self.src = root / "src"
        lib = self.src / "lib.rs"
        if not lib.exists():
            raise SystemExit(f"check-layers: {lib}: no lib.rs")
        self.files: dict[tuple[str, ...], Path] = {}
        self.children: dict[tuple[str, ...], list[str]] = {}
        self._discover((), lib)
        self.reexports: dict[tuple[str, ...], dict[str, tuple[str, ...]]] = {}
        self.texts = {m: strip_comments_and_strings(p.read_text()) for m, p in self.files.items()}
        for module in self.files:
            self.reexports[module] = self._reexports(module)
        self.layers = self._layers(lib)

    def _discover(self, module: tuple[str, ...], path: Path) -> None:
        self.files[module] = path
        self.children[module] = []
        text = strip_comments_and_strings(path.read_text())
        raw_lines = path.read_text().splitlines()
        lines = text.splitlines()
        # A file's own folder for its children: foo/mod.rs and lib.rs hold them beside themselves,
        # foo.rs in foo/.
        if path.name in ("mod.rs", "lib.rs"):
            folder = path.parent
        else:
            folder = path.parent / path.stem
        for idx, line in enumerate(lines):
            m = MOD_DECL.match(line)
            if not m:
                continue
            name = m.group(1)
            attr = None
            for back in range(idx - 1, max(idx - 4, -1), -1):
                pm = PATH_ATTR.search(raw_lines[back])
                if pm:
                    attr = pm.group(1)
                    break
            if attr is not None:
                child = path.parent / attr
            elif (folder / f"{name}.rs").exists():
                child = folder / f"{name}.rs"
            else:
                child = folder / name / "mod.rs"
            if not child.exists():
                raise SystemExit(f"check-layers: {path}: mod {name}: no file {child}")
            self.children[module].append(name)
            self._discover(module + (name,), child)

    def _use_statements(self, text: str):
        """Yields (line number, use-tree text) for every `use` statement."""
        lines = text.splitlines()
        i = 0
        while i < len(lines):
            if USE_START.match(lines[i]):
                start = i
                body = lines[i]
                while ";" not in body and i + 1 < len(lines):
                    i += 1
                    body += " " + lines[i]
                body = USE_START.sub("", body, count=1)
                body = body.split(";", 1)[0]
                yield start + 1, body.strip()
            i += 1

    @staticmethod
    def expand(tree: str) -> list[str]:
        """`a::{b, c::{d, e}}` -> ["a::b", "a::c::d", "a::c::e"] (aliases dropped)."""
        tree = re.sub(r"\s+", "", tree)
        tree = re.sub(r"\bas\w+", "", tree)
        tree = tree.replace("as_", "")  # never happens with the compressed form; kept harmless

        def parse(s: str, prefix: str) -> list[str]:
            out = []
            depth = 0
            part = ""
            for ch in s + ",":
                if ch == "{":
                    depth += 1
                elif ch == "}":
                    depth -= 1
                if ch == "," and depth == 0:
                    if part:
                        out.extend(one(part, prefix))
                    part = ""
                else:
                    part += ch
            return out

        def one(part: str, prefix: str) -> list[str]:
            if "{" in part:
                head, rest = part.split("{", 1)
                inner = rest[: rest.rfind("}")]
                return parse(inner, prefix + head)
            return [prefix + part]

        return parse(tree, "")

    def _context(self, module: tuple[str, ...], text: str):
        """Per line: the module path a `super`/`self` on that line is relative to."""
        stack: list[tuple[str, int]] = []
        depth = 0
        per_line = []
        for line in text.splitlines():
            m = INLINE_MOD.match(line)
            per_line.append(module + tuple(name for name, _ in stack))
            if m:
                stack.append((m.group(1), depth))
                per_line[-1] = module + tuple(name for name, _ in stack)
            for ch in line:
                if ch == "{":
                    depth += 1
                elif ch == "}":
                    depth -= 1
                    if stack and depth == stack[-1][1]:
                        stack.pop()
        return per_line

    def _absolute(self, path: str, here: tuple[str, ...]) -> tuple[str, ...] | None:
        parts = [p for p in path.split("::") if p]
        if not parts:
            return None
        if parts[0] == "crate":
            base: list[str] = []
            parts = parts[1:]
        elif parts[0] in ("super", "self"):
            base = list(here)
            while parts and parts[0] in ("super", "self"):
                if parts[0] == "super":
                    if not base:
                        return None
                    base.pop()
                parts = parts[1:]
        else:
            return None
        return tuple(base + parts)

    def _reexports(self, module: tuple[str, ...]) -> dict[str, tuple[str, ...]]:
        """Names `module` re-exports from a descendant: name -> absolute path of its source."""
        out: dict[str, tuple[str, ...]] = {}
        text = self.texts[module]
        for _, tree in self._use_statements(text):
            if not tree.startswith(("self::", "crate::")) and not re.match(r"^\w", tree):
                continue
            for path in self.expand(tree):
                parts = path.split("::")
                if parts[0] in self.children[module]:
                    parts = ["self"] + parts
                absolute = self._absolute("::".join(parts), module)
                if absolute and absolute[: len(module)] == module and len(absolute) > len(module):
                    out[absolute[-1]] = absolute
        return out

    def resolve(self, absolute: tuple[str, ...]) -> tuple[str, ...]:
        """The file module that defines what `absolute` names."""
        for _ in range(8):
            best = ()
            for length in range(len(absolute), -1, -1):
                if absolute[:length] in self.files:
                    best = absolute[:length]
                    break
            rest = absolute[len(best) :]
            if rest and rest[0] in self.reexports.get(best, {}):
                target = self.reexports[best][rest[0]]
                if target != absolute:
                    absolute = target + rest[1:]
                    continue
            return best
        return best

    def references(self):
        """Yields (from module, line, to module, text) for each reference to another file module."""
        for module, text in self.texts.items():
            context = self._context(module, text)
            seen = set()
            items: list[tuple[int, str]] = []
            for line_no, tree in self._use_statements(text):
                for path in self.expand(tree):
                    first = path.split("::")[0]
                    here = context[line_no - 1]
                    if first in ("crate", "super", "self"):
                        items.append((line_no, path))
                    elif first in self.children.get(here, []):
                        items.append((line_no, "self::" + path))
            for idx, line in enumerate(text.splitlines()):
                if USE_START.match(line):
                    continue
                for m in INLINE_PATH.finditer(line):
                    items.append((idx + 1, m.group(0)))
            for line_no, path in items:
                here = context[line_no - 1]
                absolute = self._absolute(path, here)
                if absolute is None:
                    continue
                target = self.resolve(absolute)
                if target == module or (target, line_no) in seen:
                    continue
                # A parent naming its own descendant (declaring or re-exporting it) is not a use
                # of a lower layer by a higher one in the sense checked here: it is the parent.
                if target[: len(module)] == module:
                    continue
                seen.add((target, line_no))
                yield module, line_no, target, path

    def _layers(self, lib: Path) -> dict[str, int]:
        # A layer is a numbered line and its indented continuation lines; its modules are the
        # names in backticks before the first colon.
        texts: list[tuple[int, str]] = []
        in_block = False
        for line in lib.read_text().splitlines():
            if LAYER_HEADER.match(line):
                in_block = True
                continue
            if not in_block:
                continue
            m = LAYER_LINE.match(line)
            if m:
                texts.append((int(m.group(1)), m.group(2)))
            elif texts and line.startswith("//!   "):
                number, text = texts[-1]
                texts[-1] = (number, text + " " + line[3:].strip())
            elif texts:
                in_block = False
        layers: dict[str, int] = {}
        for number, text in texts:
            for name in re.findall(r"`(\w+)`", text.split(":", 1)[0]):
                if name in layers:
                    raise SystemExit(f"check-layers: {lib}: `{name}` is in two layers")
                layers[name] = number
        return layers


def display(module: tuple[str, ...]) -> str:
    return "::".join(module) if module else "crate"


def check(crate_dir: Path) -> list[str]:
    crate = Crate(crate_dir)
    problems = []
    lib = crate.files[()]
    top = crate.children[()]
    if not crate.layers:
        problems.append(f"{lib}: no 'Layers, lowest first' block in the crate documentation")
    for name in top if crate.layers else []:
        if name not in crate.layers:
            problems.append(f"{lib}: module `{name}` is in no layer")
    for name in crate.layers:
        if name not in top:
            problems.append(f"{lib}: layer names `{name}`, which is not a module of the crate")
    edges: dict[tuple[str, ...], set[tuple[str, ...]]] = {m: set() for m in crate.files}
    where: dict[tuple[tuple[str, ...], tuple[str, ...]], tuple[int, str]] = {}
    for module, line_no, target, path in crate.references():
        edges[module].add(target)
        where.setdefault((module, target), (line_no, path))
        if not module or not target:
            continue
        a, b = module[0], target[0]
        if a != b and a in crate.layers and b in crate.layers and crate.layers[a] < crate.layers[b]:
            problems.append(
                f"{crate.files[module]}:{line_no}: `{display(module)}` (layer {crate.layers[a]}) "
                f"uses `{path}`, in `{display(target)}` (layer {crate.layers[b]}): a lower layer "
                "names a higher one"
            )
    # Circles at any depth: among the children of each module, a child's subtree names another's
    # (uses of the parent itself are the child's frame, not a circle; see the module comment).
    for parent, children in crate.children.items():
        if len(children) < 2:
            continue
        depth = len(parent)
        graph: dict[str, set[str]] = {c: set() for c in children}
        detail: dict[tuple[str, str], tuple[tuple[str, ...], int, str]] = {}
        for module, targets in edges.items():
            if len(module) <= depth or module[:depth] != parent:
                continue
            for target in targets:
                if len(target) <= depth or target[:depth] != parent:
                    continue
                a, b = module[depth], target[depth]
                if a != b:
                    graph[a].add(b)
                    detail.setdefault((a, b), (module,) + where[(module, target)])
        for component in strongly_connected(graph):
            members = set(component)
            lines = []
            for a in component:
                for b in sorted(graph[a] & members):
                    module, line_no, path = detail[(a, b)]
                    lines.append(f"{crate.files[module].relative_to(crate_dir)}:{line_no} `{path}`")
            names = ", ".join(display(parent + (c,)) for c in component)
            problems.append(f"{crate_dir}: modules in a circle: {names} ({'; '.join(lines)})")
    return problems


def strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    """The components of more than one node (Tarjan), each sorted, in a stable order."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    components: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(components)


def main(argv: list[str]) -> int:
    dirs = [Path(a) for a in argv] or [Path(d) for d in DEFAULT_CRATES]
    problems = []
    for d in dirs:
        problems.extend(check(d))
    for p in problems:
        print(p)
    if problems:
        print(f"check-layers: {len(problems)} problem(s)", file=sys.stderr)
        return 1
    print(f"check-layers: {len(dirs)} crate(s) in order")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
