#!/usr/bin/env python3
"""Fails when a module of a crate imports a module that imports it back.

A module is a source file (`foo.rs` or `foo/mod.rs`). Module A depends on
module B when A names an item defined in B: `use crate::b::X`, `crate::b::x(...)`
in code, `super::`/`self::` paths and paths into a child (`child::x`); the
longest prefix of the path that is a module is where the path points, and
a name that module only re-exports (`pub use c::X`) is followed to the
module that defines it. A re-export is not itself a dependency unless the
re-exporting module uses the name too. `mod b;` declarations are not
dependencies, and test modules (files named tests.rs or under tests/) are
left out.
Every strongly connected component of more than one module is a cycle.
Usage: module-cycles.py CRATE_SRC_DIR...
"""
import os
import re
import sys


def modules(src):
    mods = {}
    for dirpath, _, files in os.walk(src):
        for f in files:
            if not f.endswith(".rs"):
                continue
            path = os.path.join(dirpath, f)
            rel = os.path.relpath(path, src)
            parts = rel[:-3].split(os.sep)
            if parts[-1] in ("mod", "lib", "main"):
                parts = parts[:-1]
            if "tests" in parts:
                continue
            mods[tuple(parts)] = path
    return mods


PATH = re.compile(r"\b((?:crate|super|self)(?:::[A-Za-z_][A-Za-z0-9_]*)+)")
USE_GROUP = re.compile(r"\buse\s+((?:crate|super|self)(?:::[A-Za-z_][A-Za-z0-9_]*)*)::\{([^;]*)\};", re.S)


def strip_comments(text):
    # Inline test modules (`#[cfg(test)] mod tests { ... }`) sit at the end.
    text = re.split(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{", text)[0]
    # Character and string literals (a `use` or `crate::` inside a message
    # is not a path); char literals first so '"' does not open a string.
    text = re.sub(r"'(?:\\.|[^'\\\n])'", "' '", text)
    text = re.sub(r'r(#+)"(?:.|\n)*?"\1', '""', text)
    text = re.sub(r'"(?:\\.|[^"\\])*"', '""', text)
    text = re.sub(r"//[^\n]*", "", text)
    return re.sub(r"/\*.*?\*/", "", text, flags=re.S)


def resolve(mod, path, mods):
    parts = path.split("::")
    base = list(mod)
    if parts[0] == "crate":
        base = []
    elif parts[0] == "super":
        while parts and parts[0] == "super":
            base = base[:-1]
            parts = parts[1:]
        parts = ["_"] + parts
    if parts[0] in ("crate", "self", "_"):
        full = base + parts[1:]
    else:
        full = base + parts  # relative to `mod`: a child or a name in it
    for n in range(len(full), -1, -1):
        if tuple(full[:n]) in mods:
            return tuple(full[:n])
    return None


def use_paths(text):
    """(path, is_reexport) for every `use` item, groups expanded."""
    out = []
    for m in re.finditer(r"(?m)^\s*(pub(?:\([a-z]+\))?\s+)?use\s+([^;]+);", text):
        public = m.group(1) is not None
        out += [(p, public) for p in expand(m.group(2).strip())]
    return out


def expand(tree):
    tree = re.sub(r"\s+", "", tree)
    if "{" not in tree:
        return [tree.split("as")[0] if "::" in tree else tree]
    head, rest = tree.split("{", 1)
    body = rest[: rest.rindex("}")]
    items, depth, cur = [], 0, ""
    for ch in body:
        if ch == "," and depth == 0:
            items.append(cur)
            cur = ""
            continue
        depth += ch == "{"
        depth -= ch == "}"
        cur += ch
    if cur:
        items.append(cur)
    out = []
    for it in items:
        if it == "self":
            out.append(head.rstrip(":"))
        else:
            out += expand(head + it)
    return out


def reexports(mod, text, mods):
    """name -> path, for the names `mod` re-exports."""
    out = {}
    for p, public in use_paths(strip_comments(text)):
        if public:
            name = p.split("::")[-1]
            if name != "*":
                out[name] = p
    return out


def target(mod, path, mods, exports, seen=None):
    """The module defining what `path` (written in `mod`) names."""
    t = resolve(mod, path, mods)
    if t is None:
        return None
    parts = path.split("::")
    name = parts[-1]
    seen = seen or set()
    if (t, name) in seen:
        return t
    seen.add((t, name))
    if t != mod and name in exports.get(t, {}) and t + (name,) not in mods:
        again = target(t, exports[t][name], mods, exports, seen)
        return again or t
    return t


def deps(mod, text, mods, exports):
    text = strip_comments(text)
    out = set()
    uses = use_paths(text)
    code = re.sub(r"(?m)^\s*(pub(?:\([a-z]+\))?\s+)?use\s+[^;]+;", "", text)
    code = re.sub(r"\b(pub(?:\([a-z]+\))?\s+)?mod\s+\w+\s*;", "", code)
    paths = []
    for p, public in uses:
        name = p.split("::")[-1]
        used = re.search(r"(?<![.\w])%s\b(?!\s*:(?!:))" % re.escape(name), code)
        if public and not used:
            continue  # a pure re-export
        if p.split("::")[0] in ("crate", "super", "self"):
            paths.append(p)
        elif mod + (p.split("::")[0],) in mods:
            paths.append("self::" + p)
    paths += [m.group(1) for m in PATH.finditer(code)]
    for m in re.finditer(r"(?<![:\w])([a-z_][a-z0-9_]*)((?:::[A-Za-z_][A-Za-z0-9_]*)+)", code):
        if mod + (m.group(1),) in mods:
            paths.append("self::" + m.group(1) + m.group(2))
    for p in paths:
        t = target(mod, p, mods, exports)
        if t is not None and t != mod:
            out.add(t)
    return out


def sccs(graph):
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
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
            out.append(comp)

    sys.setrecursionlimit(10000)
    for v in graph:
        if v not in index:
            visit(v)
    return out


def self_test():
    """The check can fail: a made-up crate whose two modules import each
    other (one through a parent's re-export) must be reported, and the same
    crate without the back edge must pass."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        os.makedirs(os.path.join(d, "p"))
        files = {
            "lib.rs": "mod a;\nmod p;\n",
            "a.rs": "use crate::p::Thing;\npub fn f() -> Thing { Thing }\n",
            "p/mod.rs": "mod b;\npub use b::Thing;\n",
            "p/b.rs": 'pub struct Thing;\nfn g() { let _ = "use crate::a::f;"; crate::a::f(); }\n',
        }
        for name, text in files.items():
            with open(os.path.join(d, name), "w") as f:
                f.write(text)
        mods = modules(d)
        texts = {m: open(p).read() for m, p in mods.items()}
        exports = {m: reexports(m, t, mods) for m, t in texts.items()}
        graph = {m: deps(m, texts[m], mods, exports) for m in mods}
        cyclic = [c for c in sccs(graph) if len(c) > 1]
        assert cyclic and sorted(cyclic[0]) == [("a",), ("p", "b")], cyclic
        with open(os.path.join(d, "p/b.rs"), "w") as f:
            f.write('pub struct Thing;\nfn g() { let _ = "crate::a::f()"; }\n')
        texts[("p", "b")] = open(os.path.join(d, "p/b.rs")).read()
        graph = {m: deps(m, texts[m], mods, exports) for m in mods}
        assert not [c for c in sccs(graph) if len(c) > 1], graph


def main():
    self_test()
    bad = 0
    total = 0
    for src in sys.argv[1:]:
        mods = modules(src)
        texts = {m: open(p).read() for m, p in mods.items()}
        exports = {m: reexports(m, t, mods) for m, t in texts.items()}
        graph = {m: deps(m, texts[m], mods, exports) for m in mods}
        total += sum(len(v) for v in graph.values())
        for comp in sccs(graph):
            if len(comp) > 1:
                bad += 1
                names = sorted("::".join(c) or "<root>" for c in comp)
                print(f"{src}: cycle among {', '.join(names)}")
                for c in sorted(comp):
                    back = sorted("::".join(d) or "<root>" for d in graph[c] if d in comp)
                    print(f"    {'::'.join(c) or '<root>'} -> {', '.join(back)}")
    print(f"module-cycles: {bad} cycle(s), {total} module dependencies checked")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
