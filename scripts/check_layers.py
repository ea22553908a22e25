#!/usr/bin/env python3
"""Checks the include graph against the layers of docs/architecture.md.

Every #include "folder/..." of a C++ file under the project's source folders must name its own
folder or a folder of a lower layer; two folders of one layer may not include each other. Prints
each include that breaks the rule (file:line, and why) and exits 1, or prints the layers and
exits 0. Usage: scripts/check_layers.py [ROOT] (default: the project's root);
scripts/check_layers.py --self-test checks that the rule catches each kind of break in a tree it
writes to a temporary folder.
"""
import pathlib
import re
import sys

# Top to bottom, as in docs/architecture.md's table. A folder is the first one or two parts of a
# path, whichever the table names.
LAYERS = [
    ("programs", ["apps/run", "apps/shear", "bench", "fuzz", "python", "examples"]),
    ("studies", ["studies"]),
    ("application support", ["support"]),
    ("modules", ["forces", "integrators", "poststep", "observables"]),
    ("engine", ["engine"]),
]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def folder_of(rel):
    parts = pathlib.PurePosixPath(rel).parts
    for _, folders in LAYERS:
        for f in folders:
            fp = tuple(f.split("/"))
            if parts[: len(fp)] == fp:
                return f
    return None


def layer_of(folder):
    for i, (_, folders) in enumerate(LAYERS):
        if folder in folders:
            return i
    return None


def main(argv):
    root = pathlib.Path(argv[1] if len(argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    broken, edges = [], set()
    sources = [p for p in root.rglob("*") if p.suffix in (".cc", ".h") and p.is_file()]
    for path in sorted(sources):
        rel = path.relative_to(root).as_posix()
        here = folder_of(rel)
        if here is None:  # tests, build folders and the like
            continue
        for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = folder_of(m.group(1))
            first = m.group(1).split("/")[0]
            if target is None and "/" in m.group(1) and first != "tests" and (root / first).is_dir():
                broken.append(f"{rel}:{n}: includes {m.group(1)}, in a folder that no layer of "
                              "docs/architecture.md names")
                continue
            if target is None or target == here:
                continue
            edges.add((here, target))
            if layer_of(target) < layer_of(here):
                broken.append(f"{rel}:{n}: {here} ({LAYERS[layer_of(here)][0]}) includes "
                              f"{m.group(1)}, a layer above it ({LAYERS[layer_of(target)][0]})")
            elif layer_of(target) == layer_of(here):
                broken.append(f"{rel}:{n}: {here} includes {m.group(1)}, a folder of its own "
                              f"layer ({LAYERS[layer_of(here)][0]})")
    if broken:
        print("\n".join(broken))
        print(f"check_layers: {len(broken)} include(s) against the layers of docs/architecture.md",
              file=sys.stderr)
        return 1
    for name, folders in LAYERS:
        below = sorted({t for h, t in edges if h in folders})
        print(f"{name}: {', '.join(folders)} -> {', '.join(below) if below else '(nothing)'}")
    print(f"check_layers: {len(edges)} folder-to-folder include edges, all downwards")
    return 0


def self_test():
    import contextlib
    import io
    import tempfile
    cases = {  # file -> include: each must be refused
        "poststep/A.cc": "forces/B.h",  # a folder of its own layer
        "engine/C.cc": "studies/D.h",  # a layer above
        "studies/E.cc": "apps/common/F.h",  # a folder no layer names
    }
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        for f in ["forces/B.h", "studies/D.h", "apps/common/F.h", "engine/G.h"]:
            (root / f).parent.mkdir(parents=True, exist_ok=True)
            (root / f).write_text("#pragma once\n")
        (root / "observables").mkdir()
        (root / "observables/H.cc").write_text('#include "engine/G.h"\n')  # allowed
        for f, inc in cases.items():
            (root / f).parent.mkdir(parents=True, exist_ok=True)
            (root / f).write_text(f'#include "{inc}"\n')
        out = io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
            rc = main(["", str(root)])
        lines = out.getvalue().splitlines()
        missed = [f for f in cases if not any(line.startswith(f + ":") for line in lines)]
        wrong = [line for line in lines if line.startswith("observables/")]
        if rc != 1 or missed or wrong or len(lines) != len(cases):
            print(f"check_layers self-test failed: rc {rc}, missed {missed}, wrongly refused {wrong}")
            return 1
    print(f"check_layers self-test: the {len(cases)} kinds of break are caught, the allowed include passes")
    return 0


if __name__ == "__main__":
    sys.exit(self_test() if sys.argv[1:] == ["--self-test"] else main(sys.argv))
