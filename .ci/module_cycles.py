#!/usr/bin/env python3
"""Import circles between the modules of each crate: a module (one file) depends on another
when it names it in a path (`use crate::a::b`, `super::x`, `crate::a::f()`), on the module
that holds the item named, or, for a name a module re-exports (`pub use child::X`), on the
re-exporting module. Declaring a child (`mod child;`) is not a dependency; re-exporting from it
is. Prints every circle (a strongly connected component of two or more modules: a module that
re-exports from a child that imports it back is one), then every circle between the crate's
top-level modules (its layers: one depends on another when any module inside it does), and
exits 1 when there is one.

Usage: python3 .ci/module_cycles.py [crate_src_dir ...]  (default: src crates/*/src)
"""
import re
import sys
from pathlib import Path

USE_RE = re.compile(r"\buse\s+([^;]+);", re.S)
PATH_RE = re.compile(r"(?<![A-Za-z0-9_:])((?:[A-Za-z_][A-Za-z0-9_]*)(?:\s*::\s*(?:super|[A-Za-z_][A-Za-z0-9_]*))+)")
MOD_DECL = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+([a-z_][a-z0-9_]*)\s*;", re.M)
INLINE_MOD = re.compile(r"^\s*(?:#\[[^\]]*\]\s*)*(?:pub(?:\([^)]*\))?\s+)?mod\s+([a-z_][a-z0-9_]*)\s*\{", re.M)


def strip_comments_and_strings(text):
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
        elif c == "r" and re.match(r'r#*"', text[i:i + 10]) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'r(#*)"', text[i:])
            end = '"' + m.group(1)
            j = text.find(end, i + len(m.group(0)))
            out.append('""')
            i = n if j < 0 else j + len(end)
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append('""')
            i = j + 1
        elif c == "'" and re.match(r"'(\\.|[^\\'])'", text[i:i + 4]):
            m = re.match(r"'(\\.|[^\\'])'", text[i:])
            out.append("' '")
            i += len(m.group(0))
        else:
            out.append(c)
            i += 1
    return "".join(out)


def expand_use(tree):
    """`a::{b, c::{d, e}}` -> ['a::b', 'a::c::d', 'a::c::e'] (aliases and globs dropped)."""
    tree = re.sub(r"\s+as\s+\w+", "", tree)
    tree = re.sub(r"\s+", "", tree)

    def split_top(s):
        parts, depth, cur = [], 0, ""
        for ch in s:
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
            if ch == "," and depth == 0:
                parts.append(cur)
                cur = ""
            else:
                cur += ch
        if cur:
            parts.append(cur)
        return parts

    def go(prefix, s):
        i = s.find("{")
        if i < 0:
            return [prefix + s]
        head, body = s[:i], s[i + 1:s.rfind("}")]
        res = []
        for part in split_top(body):
            res += go(prefix + head, part)
        return res

    return [p for p in go("", tree) if p]


class Crate:
    def __init__(self, src):
        self.src = Path(src)
        self.files = {}  # module path tuple -> file
        root = self.src / "lib.rs"
        if not root.exists():
            root = self.src / "main.rs"
        self.walk((), root)
        self.deps = {m: set() for m in self.files}

    def walk(self, path, file):
        self.files[path] = file
        text = strip_comments_and_strings(file.read_text())
        base = file.parent if file.name in ("lib.rs", "main.rs", "mod.rs") else file.parent / file.stem
        for name in MOD_DECL.findall(text):
            for cand in (base / f"{name}.rs", base / name / "mod.rs"):
                if cand.exists():
                    self.walk(path + (name,), cand)
                    break

    def resolve(self, here, segments):
        """The module a path names (the deepest module prefix), following re-exports one
        level: `m::X` where m re-exports X from a child resolves to m (the re-exporter)."""
        segs = list(segments)
        if not segs:
            return None
        if segs[0] == "crate":
            mod, segs = (), segs[1:]
        elif segs[0] == "self":
            mod, segs = here, segs[1:]
        elif segs[0] == "super":
            mod = here
            while segs and segs[0] == "super":
                mod, segs = mod[:-1], segs[1:]
        else:
            # A name in scope: a child module of `here`, else an external crate.
            if tuple(here) + (segs[0],) in self.files:
                mod = tuple(here)
            else:
                return None
        while segs and mod + (segs[0],) in self.files:
            mod, segs = mod + (segs[0],), segs[1:]
        return mod

    def scan(self):
        for mod, file in self.files.items():
            text = strip_comments_and_strings(file.read_text())
            # Inline modules (tests): their `super` is this file's module.
            spans = []
            for m in INLINE_MOD.finditer(text):
                depth, j = 0, m.end() - 1
                while j < len(text):
                    if text[j] == "{":
                        depth += 1
                    elif text[j] == "}":
                        depth -= 1
                        if depth == 0:
                            break
                    j += 1
                spans.append((m.start(), j, m.group(1)))

            def scope(pos):
                for a, b, name in spans:
                    if a <= pos <= b:
                        return mod + (name,)
                return mod

            for m in USE_RE.finditer(text):
                here = scope(m.start())
                for path in expand_use(m.group(1)):
                    segs = [s for s in path.split("::") if s and s != "*"]
                    target = self.resolve(here, segs)
                    if target is not None:
                        self.add(mod, target)
            for m in PATH_RE.finditer(text):
                segs = [s.strip() for s in m.group(1).split("::")]
                target = self.resolve(scope(m.start()), segs)
                if target is not None:
                    self.add(mod, target)

    def add(self, a, b):
        # A module and its own inline test module are one file.
        if b[:len(a)] == a and b not in self.files:
            return
        if a != b and b in self.files:
            self.deps[a].add(b)


def top_level(crate):
    """The graph of the crate's top-level modules: one depends on another when any module
    inside it depends on any module inside the other (the layers the docs describe)."""
    deps = {}
    for a, targets in crate.deps.items():
        ta = a[:1]
        deps.setdefault(ta, set())
        for b in targets:
            tb = b[:1]
            if tb != ta and ta and tb:
                deps[ta].add(tb)
    return deps


def circles(crate, graph=None):
    graph = crate.deps if graph is None else graph
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]
    sys.setrecursionlimit(10000)

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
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

    for v in graph:
        if v not in index:
            strong(v)
    return out


def name(crate, m):
    return str(crate.files[m])


def main(args):
    dirs = args or ["src"] + [str(p) for p in sorted(Path("crates").glob("*/src"))]
    found = 0
    for d in dirs:
        crate = Crate(d)
        crate.scan()
        for comp in circles(crate):
            found += 1
            print(f"circle in {d}: " + " <-> ".join("::".join(m) or "(crate root)" for m in comp))
            for a in comp:
                for b in sorted(crate.deps[a]):
                    if b in comp:
                        print(f"    {name(crate, a)} -> {name(crate, b)}")
        layers = top_level(crate)
        for comp in circles(crate, layers):
            found += 1
            print(f"circle between the top-level modules of {d}: " + " <-> ".join("::".join(m) for m in comp))
            for a in comp:
                for b in sorted(layers[a]):
                    if b in comp:
                        why = [(x, y) for x in crate.deps for y in crate.deps[x] if x[:1] == a and y[:1] == b]
                        print(f"    {'::'.join(a)} -> {'::'.join(b)} ({name(crate, why[0][0])} -> {name(crate, why[0][1])})")
    if found:
        print(f"{found} import circles")
        return 1
    print("no import circles")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
