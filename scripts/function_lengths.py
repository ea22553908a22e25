#!/usr/bin/python3
"""Lists the C++ functions longer than a bound (the style sheet's 80 lines outside tests and
bench; docs/architecture.md), counted from the line of the opening brace's signature to the
closing brace, and exits 1 if there is one.

  function_lengths.py [--max 80] [--top N] [DIR ...]      (default: the engine's folders)
  function_lengths.py --self-test

A function is a brace block at namespace or class level whose head (the text since the last
';', '{' or '}') ends in ')' and optional qualifiers, or a constructor's initialiser list, and
is not a control statement; lambdas and blocks inside it count as its lines. Comments, strings
and preprocessor lines are blanked first. A heuristic, not a parser: it is tested below on the
shapes this tree has.
"""
import argparse
import os
import re
import sys
import tempfile

DEFAULT_DIRS = ["engine", "forces", "integrators", "observables", "poststep", "studies", "support",
                "apps", "python"]
CONTROL = re.compile(r"\b(if|for|while|switch|catch|do|else|return)\b[^;]*$")
HEAD = re.compile(r"\)\s*(const|noexcept|override|final|mutable|->\s*[\w:<>,\s\*&]+|\s)*$")
INIT_LIST = re.compile(r"\)\s*(noexcept\s*)?:\s*[\w:]+\s*[\(\{]")


def blank(text):
    """The source with comments, string and character literals and preprocessor lines replaced
    by spaces (newlines kept, so that line numbers stay)."""
    out, i, n = [], 0, len(text)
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
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j, n - 1) - i + 1))
            i = j + 1
        elif c == "#" and (i == 0 or text[i - 1] == "\n" or text[:i].rstrip(" \t").endswith("\n")):
            j = i
            while True:  # a preprocessor line, with its continuations
                k = text.find("\n", j)
                k = n if k < 0 else k
                if k > 0 and text[k - 1] == "\\" and k < n:
                    j = k + 1
                    continue
                break
            out.append(re.sub(r"[^\n]", " ", text[i:k]))
            i = k
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """(name, first line, last line) of every function found in one file's text."""
    src = blank(text)
    found, stack, head_start = [], [], 0  # stack: (kind, start line, name) per open brace
    line = 1
    for i, c in enumerate(src):
        if c == "\n":
            line += 1
        elif c in ";":
            head_start = i + 1
        elif c == "{":
            head = src[head_start:i]
            inside = any(k == "function" for k, _, _ in stack)
            flat = " ".join(head.split())
            if not inside and INIT_LIST.search(flat) and re.search(r"\w$", head):
                stack.append(("init", line, None))  # a member's brace initialiser: b_{2}
                continue
            is_fn = (not inside and flat and not CONTROL.search(flat)
                     and (HEAD.search(flat) or INIT_LIST.search(flat))
                     and not re.search(r"=\s*$", flat))
            if is_fn:
                m = re.search(r"([~\w:]+)\s*\((?:[^()]|\([^()]*\))*\)[^()]*$", flat.split(" : ")[0] if " : " in flat else flat)
                name = m.group(1) if m else flat[:40]
                first = line - head.lstrip().count("\n")
                stack.append(("function", first, name))
            else:
                stack.append(("block", line, None))
            head_start = i + 1
        elif c == "}":
            if stack:
                kind, first, name = stack.pop()
                if kind == "init":
                    continue
                if kind == "function":
                    found.append((name, first, line))
            head_start = i + 1
    return found


def scan(dirs, bound):
    long = []
    for d in dirs:
        for root, _, files in os.walk(d):
            for f in sorted(files):
                if f.endswith((".cc", ".h", ".cpp")):
                    path = os.path.join(root, f)
                    with open(path, encoding="utf-8", errors="replace") as fh:
                        for name, a, b in functions(fh.read()):
                            if b - a + 1 > bound:
                                long.append((b - a + 1, path, a, name))
    return sorted(long, reverse=True)


def self_test():
    cases = {
        "plain": ("int f(int a) {\n  return a;\n}\n", [("f", 1, 3)]),
        "qualified": ("namespace n {\ndouble A::g() const {\n  if (x) {\n  }\n}\n}\n", [("A::g", 2, 5)]),
        "init list": ("S::S(int a)\n    : a_(a), b_{2} {\n  x();\n}\n", [("S::S", 1, 4)]),
        "lambda inside": ("void h() {\n  auto l = [](int) {\n    return 1;\n  };\n}\n", [("h", 1, 5)]),
        "class methods": ("struct T {\n  int m() { return 1; }\n  int v = 2;\n};\n", [("m", 2, 2)]),
        "comment brace": ("void k() {\n  // }\n  const char* s = \"}\";\n}\n", [("k", 1, 4)]),
        "macro": ("PYBIND11_MODULE(x, m) {\n  m.def();\n}\n", [("PYBIND11_MODULE", 1, 3)]),
        "array init": ("int a[] = {1, 2};\nvoid z() {\n}\n", [("z", 2, 3)]),
    }
    bad = 0
    for name, (src, want) in cases.items():
        got = functions(src)
        ok = got == want
        bad += not ok
        print(f"{'ok' if ok else 'FAIL'}: {name}: {got}" + ("" if ok else f" (want {want})"))
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "long.cc"), "w") as f:
            f.write("void big() {\n" + "  x();\n" * 90 + "}\n")
        got = scan([d], 80)
        ok = len(got) == 1 and got[0][0] == 92
        bad += not ok
        print(f"{'ok' if ok else 'FAIL'}: a 92-line function is found over 80: {got}")
    return 1 if bad else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="*")
    ap.add_argument("--max", type=int, default=80)
    ap.add_argument("--top", type=int, help="list the N longest functions, whatever their length")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    if a.self_test:
        sys.exit(self_test())
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    dirs = a.dirs or [os.path.join(root, d) for d in DEFAULT_DIRS]
    missing = [d for d in dirs if not os.path.isdir(d)]
    if missing:
        print(f"function_lengths.py: error: no such folder: {', '.join(missing)}", file=sys.stderr)
        sys.exit(2)
    if a.top:
        for length, path, first, name in scan(dirs, 0)[:a.top]:
            print(f"{length:4d}  {os.path.relpath(path, root)}:{first}  {name}")
        return
    long = scan(dirs, a.max)
    for length, path, first, name in long:
        print(f"{os.path.relpath(path, root)}:{first}: {name} has {length} lines (at most {a.max})")
    if long:
        sys.exit(1)
    print(f"function_lengths.py: no function over {a.max} lines in {len(dirs)} folders")


if __name__ == "__main__":
    main()
