#!/usr/bin/env python3
"""Checks the workspace's layering rules that Cargo itself does not enforce.

1. No import cycle between the modules of a crate. A module is a file (`a.rs`, `a/mod.rs`,
   `a/b.rs`) reached from the crate root (`lib.rs`, `main.rs`) by `mod` declarations. Module A
   depends on module B when A's code names a path into B: `crate::b::X`, `super::X`,
   `self::b::X`, or `b::X` for a child `b` of A (in `use` trees and in expressions alike).
   A path is attributed to the longest module prefix it names. Not counted: `#[cfg(test)]`
   modules (tests read everything they test), and a parent's `pub use` of its own
   descendants (the facade of a module is not a dependency of it).
2. The crate graph (from `cargo metadata`, normal dependencies, transitively): the statistics
   and plotting crates depend on neither the solver nor the study engine; only the plotting
   crate depends on `plotters`, only the binary on `clap` and only the Python extension
   (`tipoff-py`, which reaches neither the CLI nor plotting) on `pyo3`; the solver names no crate of
   parallelism, file formats or user interface (rayon, toml, serde_json, csv, indicatif);
   egobox-ego (the optimizer's optional `ego` feature) is named only by `tipoff-optimize` and
   is in no crate's default build: the rules are checked on the default graph and on the
   graph with `--features tipoff-optimize/ego`. And the features (`cargo tree`): `cargo run
   --bin sweep`, maturin's build of tipoff-py and tipoff-optimize's `--features ego` build
   (its packages shared with the default graph, but for EGO_OWN) resolve each package with
   the features of `cargo test --workspace`, so none recompiles the solver's tree.
3. No non-test function over MAX_LINES lines, counted from the line of its `fn` keyword to
   the line of its closing brace, both included (blank and comment lines inside count), in
   the crates' `src/`, `examples/`, `benches/` and `build.rs`; `tests/` and `#[cfg(test)]`
   modules are not counted.

    python3 scripts/check_layers.py            # the workspace: exit 1 on a cycle or a long fn
    python3 scripts/check_layers.py --report   # also the module graph and the longest fns
    python3 scripts/check_layers.py --self-test
    python3 scripts/check_layers.py --no-deps  # without the crate-graph rules (no cargo)

`--self-test` builds small crates in a temporary directory, one with a cycle (the check must
fail on it) and its fixed twin (the check must pass), so the check is known to be able to fail.
"""

from __future__ import annotations

import argparse
import re
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

MAX_LINES = 100
IDENT = r"[A-Za-z_][A-Za-z0-9_]*"


# ---------------------------------------------------------------------------------------------
# Lexing: comments and literals blanked, line structure kept.


def strip_code(text: str) -> str:
    """The text with comments and the insides of string/char literals replaced by spaces
    (newlines kept), so braces and paths can be found with plain scanning."""
    out = []
    i, n = 0, len(text)

    def blank(s: str) -> str:
        return "".join(c if c == "\n" else " " for c in s)

    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(blank(text[i:j]))
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(blank(text[i:j]))
            i = j
        elif re.match(r'(b|c)?r#*"', text[i:i + 40]) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'(b|c)?r(#*)"', text[i:])
            hashes = m.group(2)
            end = text.find('"' + hashes, i + m.end())
            end = n if end < 0 else end + 1 + len(hashes)
            out.append('""' + blank(text[i + 2:end]))
            i = end
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append('"' + blank(text[i + 1:j]) + '"')
            i = j + 1
        elif c == "'":
            m = re.match(r"'(\\(x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]+\}|.)|[^\\'])'", text[i:])
            if m:
                out.append("' '" + " " * (m.end() - 3))
                i += m.end()
            else:  # a lifetime
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def matching_brace(code: str, open_at: int) -> int:
    """Index of the `}` closing the `{` at `open_at` (code already stripped)."""
    depth = 0
    for j in range(open_at, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    raise ValueError("unbalanced braces")


def drop_test_items(code: str) -> tuple[str, set[str]]:
    """The code with `#[cfg(test)]` items blanked, and the names of `#[cfg(test)] mod x;`."""
    test_mods = set()
    pattern = re.compile(r"#\[cfg\(test\)\]\s*(#!?\[[^\]]*\]\s*)*(pub(\([^)]*\))?\s+)?(mod|fn|impl|use)\b")
    while True:
        m = pattern.search(code)
        if not m:
            return code, test_mods
        start = m.start()
        semi = code.find(";", m.end())
        brace = code.find("{", m.end())
        if semi >= 0 and (brace < 0 or semi < brace):
            decl = code[m.end():semi]
            if m.group(4) == "mod":
                test_mods.add(decl.strip())
            end = semi
        else:
            end = matching_brace(code, brace)
        code = code[:start] + "".join(ch if ch == "\n" else " " for ch in code[start:end + 1]) + code[end + 1:]


# ---------------------------------------------------------------------------------------------
# Modules and their dependencies.


@dataclass
class Module:
    path: tuple[str, ...]  # () for the crate root
    file: Path
    code: str = ""
    children: list[str] = field(default_factory=list)


def load_modules(root_file: Path) -> dict[tuple[str, ...], Module]:
    """Every file module reached from a crate root by `mod x;` declarations (tests left out)."""
    mods: dict[tuple[str, ...], Module] = {}

    def visit(path: tuple[str, ...], file: Path, dir_for_children: Path) -> None:
        code, test_mods = drop_test_items(strip_code(file.read_text()))
        mod = Module(path, file, code)
        mods[path] = mod
        for m in re.finditer(rf"(?m)^\s*(pub(\([^)]*\))?\s+)?mod\s+({IDENT})\s*;", code):
            name = m.group(3)
            if name in test_mods:
                continue
            for cand in (dir_for_children / f"{name}.rs", dir_for_children / name / "mod.rs"):
                if cand.exists():
                    mod.children.append(name)
                    visit(path + (name,), cand, cand.parent / name if cand.name != "mod.rs" else cand.parent)
                    break

    visit((), root_file, root_file.parent)
    return mods


def use_tree_paths(code: str, start: int) -> list[list[str]]:
    """The paths of the use tree (or expression path) beginning at `start` (at its first
    segment), each as its segments."""
    pos = start

    def skip_ws() -> None:
        nonlocal pos
        while pos < len(code) and code[pos].isspace():
            pos += 1

    def tree(prefix: list[str]) -> list[list[str]]:
        nonlocal pos
        skip_ws()
        if pos < len(code) and code[pos] == "{":
            pos += 1
            paths: list[list[str]] = []
            while True:
                skip_ws()
                if pos < len(code) and code[pos] == "}":
                    pos += 1
                    return paths or [prefix]
                paths += tree(prefix)
                skip_ws()
                if pos < len(code) and code[pos] == ",":
                    pos += 1
        if pos < len(code) and code[pos] == "*":
            pos += 1
            return [prefix]
        m = re.compile(IDENT).match(code, pos)
        if not m:
            return [prefix]
        pos = m.end()
        seg = m.group(0)
        skip_ws()
        if code.startswith("::", pos):
            pos += 2
            return tree(prefix + [seg])
        return [prefix + [seg]]

    return tree([])


def resolve(mods: dict, here: tuple[str, ...], segs: list[str]) -> tuple[str, ...] | None:
    """The module a path names (its longest module prefix), from module `here`."""
    if not segs:
        return None
    head, rest = segs[0], segs[1:]
    if head == "crate":
        base: tuple[str, ...] = ()
    elif head == "self":
        base = here
    elif head == "super":
        base = here
        while head == "super":
            if not base:
                return None
            base = base[:-1]
            if not rest:
                return base
            head, rest = rest[0], rest[1:]
        rest = [head] + rest
    else:
        if head not in mods[here].children:
            return None
        base, rest = here + (head,), rest
    target = base
    for s in rest:
        if target + (s,) in mods:
            target = target + (s,)
        else:
            break
    return target


def dependencies(mods: dict) -> dict[tuple, dict[tuple, int]]:
    """Edges: module -> {module it depends on: a line where it does}."""
    edges: dict[tuple, dict[tuple, int]] = {p: {} for p in mods}
    for here, mod in mods.items():
        code = mod.code
        heads = ["crate", "super", "self"] + mod.children
        pattern = re.compile(rf"(?<![A-Za-z0-9_:])({'|'.join(map(re.escape, heads))})\s*::")
        for m in pattern.finditer(code):
            line_start = code.rfind("\n", 0, m.start()) + 1
            stmt = code[line_start:m.start()]
            reexport = re.search(r"\bpub(\([^)]*\))?\s+use\b", stmt) is not None
            for segs in use_tree_paths(code, m.start()):
                target = resolve(mods, here, segs)
                if target is None or target == here:
                    continue
                if reexport and target[: len(here)] == here:
                    continue  # a facade re-exporting its own descendants
                line = code.count("\n", 0, m.start()) + 1
                edges[here].setdefault(target, line)
    return edges


def cycles(edges: dict[tuple, dict[tuple, int]]) -> list[list[tuple]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict = {}
    low: dict = {}
    stack: list = []
    on: set = set()
    out: list[list[tuple]] = []
    counter = [0]

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            strong(v)
    return out


def name(path: tuple[str, ...]) -> str:
    return "::".join(path) or "(root)"


# ---------------------------------------------------------------------------------------------
# Function lengths.


def long_functions(file: Path, limit: int) -> list[tuple[int, str, int]]:
    """(lines, name, first line) of each non-test function of `file` longer than `limit`."""
    code, _ = drop_test_items(strip_code(file.read_text()))
    found = []
    for m in re.finditer(rf"\bfn\s+({IDENT})", code):
        j = m.end()
        depth = 0
        while j < len(code):
            ch = code[j]
            if ch in "([<":
                depth += 1
            elif ch in ")]>" and not (ch == ">" and code[j - 1] == "-"):
                depth -= 1
            elif ch == ";" and depth <= 0:
                j = -1
                break
            elif ch == "{" and depth <= 0:
                break
            j += 1
        if j < 0 or j >= len(code):
            continue
        end = matching_brace(code, j)
        first = code.count("\n", 0, m.start()) + 1
        last = code.count("\n", 0, end) + 1
        if last - first + 1 > limit:
            found.append((last - first + 1, m.group(1), first))
    return found


# ---------------------------------------------------------------------------------------------
# The crate graph.

# (crate, dependency it must not have, directly or through others, among normal dependencies)
FORBIDDEN = [
    ("tipoff-stats", "tipoff"), ("tipoff-stats", "tipoff-study"), ("tipoff-stats", "plotters"),
    ("tipoff-plot", "tipoff"), ("tipoff-plot", "tipoff-study"),
    ("tipoff", "tipoff-study"), ("tipoff", "tipoff-plot"), ("tipoff", "clap"), ("tipoff", "plotters"),
    ("tipoff-study", "plotters"), ("tipoff-study", "clap"), ("tipoff-study", "tipoff-plot"),
    ("tipoff-study", "tipoff-optimize"), ("tipoff-study", "cobyla"), ("tipoff-study", "egobox-ego"),
    ("tipoff-optimize", "plotters"), ("tipoff-optimize", "clap"), ("tipoff-optimize", "tipoff-plot"),
    # The Python extension is the engine's other front end: no CLI, no plotting.
    ("tipoff-py", "sweep"), ("tipoff-py", "clap"), ("tipoff-py", "tipoff-plot"), ("tipoff-py", "plotters"),
]
# (dependency, the only workspace crate that may name it directly)
ONLY = [
    ("plotters", "tipoff-plot"), ("clap", "sweep"), ("cobyla", "tipoff-optimize"), ("pyo3", "tipoff-py"),
    ("egobox-ego", "tipoff-optimize"),
]
# Optional dependencies no crate's default build may reach (behind a cargo feature, and the
# feature that brings them in: the graph checked with it too).
NOT_DEFAULT = [("egobox-ego", "tipoff-optimize/ego")]
# (crate, dependencies it must not name directly): the solver does no parallelism, file formats,
# progress display (rayon reaches it only inside faer, through diffsol's linear algebra).
NOT_DIRECT = [("tipoff", ("rayon", "toml", "serde_json", "indicatif", "csv"))]


def dependency_violations(metadata: dict, opaque: frozenset[str] = frozenset()) -> list[str]:
    """The crate-graph rules broken by `cargo metadata`'s resolved graph; the transitive rules
    do not descend into the crates `opaque` (a dependency's own dependencies)."""
    names = {p["id"]: p["name"] for p in metadata["packages"]}
    members = {names[m] for m in metadata["workspace_members"]}
    normal: dict[str, set[str]] = {}
    for node in metadata["resolve"]["nodes"]:
        normal[names[node["id"]]] = {
            names[d["pkg"]] for d in node["deps"]
            if any(k["kind"] is None for k in d["dep_kinds"])
        }

    def closure(name: str) -> set[str]:
        seen, todo = set(), [name]
        while todo:
            n = todo.pop()
            for d in () if n in opaque else normal.get(n, ()):
                if d not in seen:
                    seen.add(d)
                    todo.append(d)
        return seen

    out = []
    for crate, dep in FORBIDDEN:
        if crate in members and dep in closure(crate):
            out.append(f"crate graph: {crate} depends on {dep}")
    for crate, deps in NOT_DIRECT:
        for dep in deps:
            if dep in normal.get(crate, ()):
                out.append(f"crate graph: {crate} depends on {dep} directly")
    for dep, owner in ONLY:
        for m in sorted(members):
            if m != owner and dep in normal.get(m, ()):
                out.append(f"crate graph: {m} depends on {dep} directly (only {owner} may)")
    return out


def check_dependencies(workspace: Path) -> list[str]:
    import json
    import subprocess

    host = subprocess.run(["rustc", "-vV"], check=True, capture_output=True, text=True).stdout
    triple = next(line.split(": ", 1)[1] for line in host.splitlines() if line.startswith("host: "))
    def metadata(*features: str) -> dict:
        text = subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--locked", "--filter-platform", triple,
             *features],
            cwd=workspace, check=True, capture_output=True, text=True,
        ).stdout
        return json.loads(text)

    default = metadata()
    out = dependency_violations(default) + default_violations(default)
    # egobox-ego names clap (for its own command line), ctrlc and env_logger unconditionally:
    # its dependencies are its own, the rules hold for what the workspace names.
    for dep, feature in NOT_DEFAULT:
        out += [f"{v} (with --features {feature})"
                for v in dependency_violations(metadata("--features", feature), frozenset([dep]))]
    return out + feature_mismatches(workspace)


def default_violations(metadata: dict) -> list[str]:
    """The members whose default build (`metadata` resolved without features) reaches a
    dependency of NOT_DEFAULT."""
    names = {p["id"]: p["name"] for p in metadata["packages"]}
    present = {names[n["id"]] for n in metadata["resolve"]["nodes"]}
    return [f"crate graph: {dep} is in the default build (only `--features {feature}` may bring it)"
            for dep, feature in NOT_DEFAULT if dep in present]


def features_of(workspace: Path, args: list[str]) -> dict[str, str]:
    """Each package's enabled features in the build `cargo tree ARGS` shows."""
    import subprocess

    text = subprocess.run(
        ["cargo", "tree", "--locked", "--prefix", "none", "-f", "{p}|{f}", *args],
        cwd=workspace, check=True, capture_output=True, text=True,
    ).stdout
    out = {}
    for line in text.splitlines():
        if "|" in line:
            pkg, feats = line.split("|", 1)
            out[pkg.split(" (")[0].strip()] = feats.replace(" (*)", "").strip()
    return out


def feature_mismatches(workspace: Path) -> list[str]:
    """Packages built with other features by the README's main job (`cargo run --bin sweep`)
    than by its test command (`cargo test --workspace`, dev-dependencies included): each such
    package, and everything above it, is compiled twice (Cargo.toml's feature alignment)."""
    # Without -p, Cargo resolves a virtual workspace's features over every member (the main
    # job's `cargo run --bin sweep` as much as the tests'); only the dev-dependencies differ.
    main = features_of(workspace, ["--workspace", "-e", "normal,build"])
    tests = features_of(workspace, ["--workspace", "-e", "normal,build,dev"])
    # maturin builds the Python extension's crate alone (`--manifest-path`).
    wheel = features_of(workspace, ["-p", "tipoff-py", "-e", "normal,build"])
    out = [
        f"features: {pkg} is built with [{a[pkg]}] by {what} but [{tests[pkg]}] by `cargo test --workspace`"
        for a, what in [(main, "`cargo run --bin sweep`"), (wheel, "maturin (crates/tipoff-py alone)")]
        for pkg in sorted(a) if pkg in tests and a[pkg] != tests[pkg]
    ]
    return out + ego_mismatches(workspace, tests)


# The packages the optimizer's `ego` build (.ci/run: `cargo test -p tipoff-optimize --features
# ego`) may build with other features than the tests: the optimizer itself, and statrs's
# `nalgebra,rand` (nalgebra 0.33 and rand 0.8 kept out of the default build) and rand_chacha's
# `serde`, both below tipoff-stats, which that build compiles again with tipoff-study (nothing
# of the solver's tree is above them).
EGO_OWN = frozenset(["tipoff-optimize", "statrs", "rand_chacha"])


def ego_mismatches(workspace: Path, tests: dict[str, str]) -> list[str]:
    """Packages of tipoff-optimize's default graph built with other features by its `ego` test
    build than by `cargo test --workspace` (except EGO_OWN): each would be compiled again, with
    everything above it (root Cargo.toml, the alignment for `ego`)."""
    command = ["-p", "tipoff-optimize", "-e", "normal,build,dev"]
    shared = features_of(workspace, command)
    ego = features_of(workspace, [*command, "--features", "ego"])
    return [
        f"features: {pkg} is built with [{ego[pkg]}] by `cargo test -p tipoff-optimize --features ego`"
        f" but [{tests[pkg]}] by `cargo test --workspace`"
        for pkg in sorted(shared)
        if pkg.split(" ")[0] not in EGO_OWN and pkg in ego and pkg in tests and ego[pkg] != tests[pkg]
    ]


# ---------------------------------------------------------------------------------------------


def crate_roots(workspace: Path) -> list[tuple[str, Path]]:
    roots = []
    for manifest in sorted(workspace.glob("crates/*/Cargo.toml")):
        crate = manifest.parent
        for root in ("src/lib.rs", "src/main.rs"):
            if (crate / root).exists():
                roots.append((f"{crate.name}/{root}", crate / root))
    return roots


def counted_files(workspace: Path) -> list[Path]:
    files = []
    for crate in sorted(p.parent for p in workspace.glob("crates/*/Cargo.toml")):
        for sub in ("src", "examples", "benches"):
            files += sorted((crate / sub).rglob("*.rs"))
        if (crate / "build.rs").exists():
            files.append(crate / "build.rs")
    return files


def check(workspace: Path, report: bool, limit: int = MAX_LINES, deps: bool = False) -> int:
    failed = False
    if deps:
        for line in check_dependencies(workspace):
            failed = True
            print(line)
    test_files: set[Path] = set()
    for label, root in crate_roots(workspace):
        mods = load_modules(root)
        edges = dependencies(mods)
        if report:
            print(f"{label}: {len(mods)} modules")
            for p in sorted(edges):
                deps = ", ".join(name(t) for t in sorted(edges[p]))
                print(f"  {name(p)} -> {deps or '-'}")
        for comp in cycles(edges):
            failed = True
            members = set(comp)
            print(f"cycle in {label}: {' <-> '.join(name(c) for c in comp)}")
            for a in comp:
                for b, line in sorted(edges[a].items()):
                    if b in members:
                        print(f"  {mods[a].file.relative_to(workspace)}:{line}: {name(a)} -> {name(b)}")
        test_files |= {m.file for m in mods.values() if m.file.name == "tests.rs"}
    longest = []
    for file in counted_files(workspace):
        if file in test_files:
            continue
        for lines, fname, first in long_functions(file, 0 if report else limit):
            longest.append((lines, f"{file.relative_to(workspace)}:{first}", fname))
    longest.sort(key=lambda t: (-t[0], t[1]))
    too_long = [t for t in longest if t[0] > limit]
    for lines, where, fname in too_long:
        failed = True
        print(f"function over {limit} lines: {where} `{fname}` ({lines} lines)")
    if report:
        print("longest functions:")
        for lines, where, fname in longest[:15]:
            print(f"  {lines:4d}  {where} `{fname}`")
    if not failed:
        graph = "the crate graph as ruled, " if deps else ""
        print(f"layers ok: {graph}no module cycle, no non-test function over {limit} lines")
    return 1 if failed else 0


def self_test() -> int:
    """The check fails on a crate with a cycle (and a long function) and passes its fixed twin."""
    with tempfile.TemporaryDirectory() as tmp:
        ws = Path(tmp)

        def crate(name: str, files: dict[str, str]) -> None:
            (ws / "crates" / name).mkdir(parents=True)
            (ws / "crates" / name / "Cargo.toml").write_text(f'[package]\nname = "{name}"\n')
            for rel, text in files.items():
                path = ws / "crates" / name / rel
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(text)

        crate("cyclic", {
            "src/lib.rs": "//! root\npub mod error;\npub mod regime;\npub use error::E;\n",
            "src/error.rs": "//! e\nuse crate::regime::Violation;\npub struct E(Violation);\n",
            "src/regime.rs": "//! r\npub struct Violation;\n"
                             "pub fn validate() -> Result<(), super::error::E> { Ok(()) }\n"
                             "#[cfg(test)]\nmod tests { use crate::*; }\n",
        })
        body = "".join(f"    let x{i} = {i};\n" for i in range(MAX_LINES))
        crate("long", {"src/lib.rs": "//! l\n/// '{' \"}\"\npub fn f() {\n" + body + "}\n"})
        first = check(ws, report=False)
        if first == 0:
            print("self-test FAILED: the cyclic crate passed")
            return 1
        for c in ("cyclic", "long"):
            for f in (ws / "crates" / c).rglob("*"):
                if f.is_file():
                    f.unlink()
        (ws / "crates" / "long" / "Cargo.toml").unlink(missing_ok=True)
        import shutil
        shutil.rmtree(ws / "crates")
        crate("layered", {
            "src/lib.rs": "//! root\npub mod error;\npub mod regime;\npub mod violation;\n",
            "src/violation.rs": "//! v\npub struct Violation;\n",
            "src/error.rs": "//! e\nuse crate::violation::Violation;\npub struct E(Violation);\n",
            "src/regime.rs": "//! r\npub fn validate() -> Result<(), super::error::E> { Ok(()) }\n"
                             "#[cfg(test)]\nmod tests { use crate::*; }\n",
        })
        if check(ws, report=False) != 0:
            print("self-test FAILED: the layered crate failed")
            return 1
    # The crate-graph rules on a synthetic resolved graph: plotting that reaches the solver
    # through the engine, and a second crate naming plotters.
    def pkg(name: str) -> dict:
        return {"id": name, "name": name}

    def node(name: str, *deps: str, kind=None) -> dict:
        return {"id": name, "deps": [{"pkg": d, "dep_kinds": [{"kind": kind}]} for d in deps]}

    bad = {
        "packages": [pkg(n) for n in ("tipoff", "tipoff-plot", "tipoff-study", "sweep", "plotters")],
        "workspace_members": ["tipoff", "tipoff-plot", "tipoff-study", "sweep"],
        "resolve": {"nodes": [
            node("tipoff"), node("plotters"), node("tipoff-study", "tipoff"),
            node("tipoff-plot", "plotters", "tipoff-study"), node("sweep", "tipoff-plot", "plotters"),
        ]},
    }
    found = dependency_violations(bad)
    expected = [
        "crate graph: tipoff-plot depends on tipoff",
        "crate graph: tipoff-plot depends on tipoff-study",
        "crate graph: sweep depends on plotters directly (only tipoff-plot may)",
    ]
    if found != expected:
        print(f"self-test FAILED: crate-graph violations {found}, expected {expected}")
        return 1
    plot = node("tipoff-plot", "plotters")
    plot["deps"].append({"pkg": "tipoff", "dep_kinds": [{"kind": "dev"}]})  # tests may
    bad["resolve"]["nodes"][3] = plot
    bad["resolve"]["nodes"][4] = node("sweep", "tipoff-plot")
    if dependency_violations(bad):
        print(f"self-test FAILED: the layered graph broke a rule: {dependency_violations(bad)}")
        return 1
    with_ego = {"packages": [pkg("tipoff-optimize"), pkg("egobox-ego")],
                "resolve": {"nodes": [node("tipoff-optimize", "egobox-ego"), node("egobox-ego")]}}
    if not default_violations(with_ego) or default_violations(bad):
        print("self-test FAILED: egobox-ego in the default graph not found, or found where absent")
        return 1
    print("self-test ok: the check fails on a cycle, a long function and a forbidden crate edge, passes without")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--report", action="store_true", help="print the module graph and the longest functions")
    ap.add_argument("--self-test", action="store_true", help="check that the check can fail")
    ap.add_argument("--max-lines", type=int, default=MAX_LINES)
    ap.add_argument("--no-deps", action="store_true", help="skip the crate-graph rules (needs no cargo)")
    ap.add_argument("workspace", nargs="?", default=Path(__file__).resolve().parent.parent, type=Path)
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    return check(args.workspace.resolve(), args.report, args.max_lines, deps=not args.no_deps)


if __name__ == "__main__":
    sys.exit(main())
