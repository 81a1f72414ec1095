"""The docstrings of the parallax Python module, from the C++ `///` comments of the headers.

Usage: docstrings.py OUT HEADER...

Writes OUT, a C++ header with one string per documented C++ entity, named after its qualified
name with `::` written `__`: the comment before `FeatureBank::observe` in namespace
`parallax::predict` becomes `doc::parallax__predict__FeatureBank__observe`. The bindings name
these (python/src/module.hpp, `PARALLAX_DOC`), so a binding whose C++ comment is gone does not
compile.

What counts as a comment:
- a block of `///` lines (not `/// @file`) before a declaration: a class, struct, enum, alias,
  function or variable. Overloads with a comment each are joined, one paragraph each;
- a trailing `///<` after a member (`int width = 0, height = 0;  ///< image size` documents
  both width and height).
Scopes are followed by braces: `namespace a::b {`, `struct X … {` and `class X … {` open a
named scope (an enum's too); any other `{` an unnamed one, in which comments are not collected (function
bodies). String and character literals and `//` comments are ignored when counting braces.
"""

import re
import sys

KEYWORDS = {"if", "for", "while", "switch", "return", "sizeof", "decltype", "static_assert",
            "alignas", "noexcept", "operator", "template", "explicit", "constexpr", "inline",
            "static", "virtual", "const", "typename", "requires"}


def code_of(line):
    """The line without string and character literals and `//` comments."""
    out, i, n = [], 0, len(line)
    while i < n:
        c = line[i]
        if line.startswith("//", i):
            break
        if c in "\"'":
            j = i + 1
            while j < n and line[j] != c:
                j += 2 if line[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
            continue
        out.append(c)
        i += 1
    return "".join(out)


def declared_name(decl):
    """The name a declaration (its text up to `{` or `;`) declares, or None."""
    decl = re.sub(r"^\s*template\s*<.*?>\s*", "", decl)
    m = re.match(r"\s*(?:enum\s+(?:class|struct)\s+|class\s+|struct\s+|union\s+)"
                 r"(?:\[\[[^\]]*\]\]\s*)?(\w+)", decl)
    if m:
        return m.group(1)
    m = re.match(r"\s*using\s+(\w+)\s*(?:\[\[[^\]]*\]\]\s*)?=", decl)
    if m:
        return m.group(1)
    paren, equal = decl.find("("), decl.find("=")
    if equal >= 0 and (paren < 0 or equal < paren):
        m = re.search(r"(\w+)\s*(?:\[[^\]]*\])?\s*$", decl[:equal])
        return m.group(1) if m else None
    if paren >= 0:
        m = re.search(r"(~?\w+)\s*$", decl[:paren])
        if m and m.group(1) not in KEYWORDS:
            return m.group(1)
        return None
    m = re.search(r"(\w+)\s*(?:\[[^\]]*\])?\s*;?\s*$", decl)
    return m.group(1) if m else None


def member_names(code):
    """The names a member declaration `T a = x, b = y;` declares (for a trailing `///<`)."""
    depth, parts, cur = 0, [], []
    for c in code:
        if c in "([{<":
            depth += 1
        elif c in ")]}>":
            depth -= 1
        if c in ",;" and depth == 0:
            parts.append("".join(cur))
            cur = []
            if c == ";":
                break
            continue
        cur.append(c)
    if cur and "".join(cur).strip():
        parts.append("".join(cur))
    names = []
    for p in parts:
        p = re.split(r"[=({]", p, maxsplit=1)[0]
        m = re.search(r"(\w+)\s*(?:\[[^\]]*\])?\s*$", p)
        if m:
            names.append(m.group(1))
    return names


def collect(path, docs):
    """Adds the comments of the header at `path` to `docs` (qualified name → paragraphs)."""
    lines = open(path, encoding="utf-8").read().splitlines()
    scopes = []  # a list of names (a namespace a::b is one entry of two) or None
    block, in_file_block = [], False
    i = 0
    while i < len(lines):
        raw = lines[i]
        stripped = raw.strip()
        if stripped.startswith("///") and not stripped.startswith("///<"):
            text = stripped[3:]
            if text.startswith(" @file") or (in_file_block and not block):
                in_file_block = True
            else:
                block.append(text[1:] if text.startswith(" ") else text)
            i += 1
            continue
        if in_file_block and not stripped.startswith("///"):
            in_file_block = False
        named = all(s is not None for s in scopes)
        prefix = [n for s in scopes for n in (s or [])]
        if block and stripped and named:
            decl, j = "", i
            while j < len(lines) and j < i + 8:
                decl += " " + code_of(lines[j]).strip()
                if re.search(r"[{;]", code_of(lines[j])) and not re.match(
                        r"\s*template\s*<[^>]*>\s*$", decl):
                    break
                j += 1
            decl = re.split(r"[{;]", decl, maxsplit=1)[0]
            name = declared_name(decl)
            if name:
                docs.setdefault("::".join(prefix + [name]), []).append("\n".join(block).strip())
        block = []  # a comment belongs to the line right after it, or to nothing
        if "///<" in raw and named:
            note = raw.split("///<", 1)[1].strip()
            for name in member_names(code_of(raw.split("///<", 1)[0])):
                docs.setdefault("::".join(prefix + [name]), []).append(note)
        code = code_of(raw)
        for m in re.finditer(r"[{}]", code):
            if m.group() == "}":
                if scopes:
                    scopes.pop()
                continue
            before = code[:m.start()]
            ns = re.search(r"\bnamespace\s+([\w:]+)\s*$", before)
            cls = re.search(r"\b(?:class|struct)\s+(\w+)\b[^;()]*$", before)
            if re.search(r"\bnamespace\s*$", before):
                scopes.append([])  # an anonymous namespace: still a named scope
            elif ns:
                scopes.append(ns.group(1).split("::"))
            elif cls:
                scopes.append([cls.group(1)])
            else:
                scopes.append(None)
        i += 1


def c_string(text):
    """A C++ raw string literal of `text`."""
    delimiter = "doc"
    while f"){delimiter}\"" in text:
        delimiter += "_"
    return f'R"{delimiter}({text}){delimiter}"'


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__.split("\n\n")[1])
    out, headers = argv[1], argv[2:]
    docs = {}
    for h in sorted(headers):
        collect(h, docs)
    lines = ["// Generated by python/docstrings.py from the headers' /// comments. Do not edit.",
             "#pragma once", "", "namespace parallax::python::doc {", ""]
    for name in sorted(docs):
        key = name.replace("::", "__")
        if not re.fullmatch(r"\w+", key):
            continue
        lines.append(f"inline constexpr const char {key}[] = {c_string((chr(10) * 2).join(docs[name]))};")
    lines += ["", "}  // namespace parallax::python::doc", ""]
    text = "\n".join(lines)
    try:
        if open(out, encoding="utf-8").read() == text:
            return  # unchanged: the units that include it need not rebuild
    except OSError:
        pass
    with open(out, "w", encoding="utf-8") as f:
        f.write(text)


if __name__ == "__main__":
    main(sys.argv)
