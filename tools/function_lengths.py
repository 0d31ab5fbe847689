#!/usr/bin/env python3
"""Lists the longest functions in src/ (C++), longest first.

    tools/function_lengths.py [-n COUNT] [--over LINES] [PATH ...]

Prints `lines  file:line  name` for the COUNT longest (default 10) functions under the given
paths (default src/). With --over, prints every function longer than LINES and exits 1 if there
is one, so that a check can use it.

A brace-matching scan, not a parser. Comments, string and character literals (raw strings
included) are blanked first; then every `{` whose preceding text ends in `) qualifiers` (const,
noexcept, override, final, a trailing return type, a member-initialiser list) and that is not
a control statement (if, for, while, switch, catch) opens a function, which ends at its matching
`}`; its name is the word before the signature's first `(`. Length counts the lines from the
line of the name to the closing brace. Limits: lambdas count inside their enclosing function
(and are not listed on their own); a function defined by a macro is missed; preprocessor
branches are read as if all were compiled; a `<` or `>` operator in a default argument before
the name, or a braced member initialiser (`a_{x}`), can make it miss or misname a function.
"""
import argparse
import pathlib
import re
import sys

CONTROL = {"if", "for", "while", "switch", "catch", "return", "sizeof", "decltype", "alignof"}


def blank(text):
    """Comments and literals replaced by spaces, newlines kept, so offsets and lines stay."""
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
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                j = n if end < 0 else end + len(m.group(1)) + 2
                out.append(re.sub(r"[^\n]", " ", text[i:j]))
                i = j
            else:
                out.append(c)
                i += 1
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            # a digit separator (1'000'000) is not a character literal
            if c == "'" and i > 0 and text[i - 1].isalnum():
                out.append(c)
                i += 1
                continue
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else text[i:j])
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def function_name(head):
    """The name before the first top-level `(` of the signature `head` (the text before `{`),
    and where it starts; (None, None) for a control statement, a lambda or no call at all."""
    depth = 0
    for k, ch in enumerate(head):
        if ch == "<":
            depth += 1
        elif ch == ">" and depth > 0:
            depth -= 1
        elif ch == "(" and depth == 0:
            m = re.search(r"((?:[~\w]+::)*(?:operator\s*[^\s(]+|[~A-Za-z_]\w*))\s*$", head[:k])
            if not m or m.group(1).split("::")[-1] in CONTROL:
                return None, None
            return m.group(1), m.start(1)
    return None, None


TAIL = re.compile(r"\)\s*(const|noexcept|override|final|mutable|volatile|&|&&|\s|->[^{;]*|"
                  r":[^{;]*)*$")


def functions(path):
    text = blank(path.read_text(errors="replace"))
    found = []
    stack = []  # (is_function, start_line, name)
    line = 1
    last = 0  # where the current statement began (after ; { or })
    for k, ch in enumerate(text):
        if ch == "\n":
            line += 1
        elif ch == "{":
            head = text[last:k]
            is_function = False
            name = None
            inside_function = any(f for f, _, _ in stack)
            if not inside_function and TAIL.search(head):
                name, at = function_name(head)
                is_function = name is not None
            start = line
            if is_function:
                start = line - text[last + at:k].count("\n")
            stack.append((is_function, start, name))
            last = k + 1
        elif ch == "}":
            if stack:
                is_function, start, name = stack.pop()
                if is_function:
                    found.append((line - start + 1, f"{path}:{start}", name))
            last = k + 1
        elif ch == ";":
            last = k + 1
    return found


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="*", default=["src"])
    parser.add_argument("-n", type=int, default=10, help="how many to list")
    parser.add_argument("--over", type=int, help="list all longer than this; exit 1 if any")
    args = parser.parse_args(argv)
    found = []
    for p in args.paths:
        root = pathlib.Path(p)
        files = [root] if root.is_file() else sorted(
            f for f in root.rglob("*") if f.suffix in {".cpp", ".hpp", ".h", ".cc"})
        for f in files:
            found += functions(f)
    found.sort(key=lambda x: (-x[0], x[1]))
    shown = [f for f in found if f[0] > args.over] if args.over is not None else found[: args.n]
    for length, where, name in shown:
        print(f"{length:5d}  {where}  {name}")
    return 1 if args.over is not None and shown else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
