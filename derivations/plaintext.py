"""LaTeX of the derivation as plain text for a terminal.

The errata items and the derived objects carry LaTeX (``sympy.latex`` output and the paper's
printed equations), which the report renders as MathML. A terminal gets
:func:`latex_to_text`: fractions as ``(a)/(b)``, ``\\cos{\\left(x \\right)}`` as ``cos(x)``,
Greek letters by name, matrices as ``[a, b; c, d]``, subscripts as ``x_1``, powers as ``x^2``.
The output of a ``sympy.latex`` expression reads back with ``sympy.sympify`` (after ``^`` ->
``**``) as the same expression; the tests hold it to that.

Examples
--------
>>> latex_to_text(r"\\frac{4 V^{2}}{\\pi k}")
'(4 V^2)/(pi k)'
>>> latex_to_text(r"\\dot\\psi_1 = \\cos{\\left(\\theta_{1} \\right)}")
"psi_1' = cos(theta_1)"
"""

from __future__ import annotations

import re

_WORDS = {
    r"\ne": " != ", r"\neq": " != ", r"\le": " <= ", r"\leq": " <= ", r"\ge": " >= ",
    r"\geq": " >= ", r"\pm": " +- ", r"\mp": " -+ ", r"\Rightarrow": " => ",
    r"\rightarrow": " -> ", r"\to": " -> ", r"\in": " in ", r"\cdot": " * ", r"\times": " * ",
    r"\quad": "  ", r"\qquad": "   ", r"\,": " ", r"\ ": " ", r"\;": " ", r"\!": "",
    r"\{": "{", r"\}": "}", r"\infty": "oo", r"\sum": "sum ", r"\prod": "prod ",
    r"\ldots": "...", r"\dots": "...", r"\rm": "", r"\displaystyle": "", r"\max": "max",
    r"\min": "min", r"\left.": "", r"\right.": "",
}
_WRAPPERS = ("text", "mathrm", "operatorname", "mathit", "mathbf", "textrm", "mbox")


def _group(s: str, i: int) -> tuple[str, int]:
    """The argument starting at ``s[i]``: a braced group, a command or one character."""
    while i < len(s) and s[i] == " ":
        i += 1
    if i >= len(s):
        return "", i
    if s[i] == "{":
        depth, j = 1, i + 1
        while j < len(s) and depth:
            depth += {"{": 1, "}": -1}.get(s[j], 0)
            j += 1
        return s[i + 1:j - 1], j
    if s[i] == "\\":
        m = re.match(r"\\([A-Za-z]+|.)", s[i:])
        if m is None:  # a lone backslash at the end: itself
            return s[i], i + 1
        return m.group(0), i + len(m.group(0))
    return s[i], i + 1


def _atomic(text: str) -> bool:
    return re.fullmatch(r"[A-Za-z0-9.]+(_[A-Za-z0-9]+)?|[A-Za-z]+\(.*\)", text) is not None \
        and text.count("(") == text.count(")")


def _wrap(text: str) -> str:
    text = text.strip()
    return text if _atomic(text) else f"({text})"


def _matrix(body: str, bracketed: bool) -> str:
    """Rows ``a, b; c, d``; in brackets unless the environment is a bare ``matrix`` (which
    sympy wraps in ``\\left[ ... \\right]`` itself)."""
    rows = [r for r in re.split(r"\\\\", body) if r.strip()]
    text = "; ".join(", ".join(_convert(c).strip() for c in r.split("&")) for r in rows)
    return f"[{text}]" if bracketed else text


def _convert(s: str) -> str:
    out: list[str] = []
    i = 0
    while i < len(s):
        c = s[i]
        if s.startswith(r"\begin{", i):
            env, j = _group(s, i + len(r"\begin"))
            end = s.find(r"\end{" + env + "}", j)
            end = len(s) if end < 0 else end
            out.append(_matrix(s[j:end], bracketed=env != "matrix"))
            i = end + len(r"\end{" + env + "}")
            continue
        if c == "\\":
            m = re.match(r"\\([A-Za-z]+|.)", s[i:])
            if m is None:  # a lone backslash at the end: dropped
                i += 1
                continue
            cmd = m.group(0)
            i += len(cmd)
            if cmd in (r"\frac", r"\tfrac", r"\dfrac"):
                num, i = _group(s, i)
                den, i = _group(s, i)
                out.append(f"{_wrap(_convert(num))}/{_wrap(_convert(den))}")
            elif cmd == r"\sqrt":
                arg, i = _group(s, i)
                out.append(f"sqrt({_convert(arg).strip()})")
            elif cmd == r"\dot":
                arg, i = _group(s, i)
                base = _convert(arg).strip()
                sub = re.match(r"_(\{[^}]*\}|[A-Za-z0-9])", s[i:])
                if sub:  # \dot\psi_1: the prime goes after the subscript
                    base += "_" + sub.group(1).strip("{}")
                    i += len(sub.group(0))
                out.append(base + "'")
            elif cmd[1:] in _WRAPPERS:
                arg, i = _group(s, i)
                out.append(arg)
            elif cmd in (r"\left", r"\right", r"\bigl", r"\bigr", r"\Bigl", r"\Bigr"):
                arg, i = _group(s, i)
                out.append(_WORDS.get(arg, arg.lstrip("\\")))
            elif cmd in _WORDS:
                out.append(_WORDS[cmd])
            elif cmd == r"\\":
                out.append("; ")
            else:  # Greek letters and functions: their names, apart from a preceding word
                name = cmd[1:]
                if out and out[-1] and (out[-1][-1].isalnum() or out[-1][-1] in "'"):
                    out.append(" ")
                out.append(name)
                if i < len(s) and (s[i].isalnum() or s[i] == "\\"):
                    out.append(" ")
            continue
        if c in "_^":
            arg, i = _group(s, i + 1)
            text = _convert(arg).strip()
            out.append(c + (text if _atomic(text) else f"({text})"))
            continue
        if c == "{":
            arg, i = _group(s, i)
            out.append(_convert(arg))
            continue
        if c == "}":
            i += 1
            continue
        out.append(c)
        i += 1
    return "".join(out)


def latex_to_text(latex: str) -> str:
    """Plain-text reading of a LaTeX fragment (inline ``$...$`` markers are dropped)."""
    text = _convert(latex.replace("$", ""))
    text = re.sub(r"([(\[{])\s+", r"\1", text)
    text = re.sub(r"\s+([)\]}])", r"\1", text)
    return re.sub(r"\s{2,}", " ", text).strip()


__all__ = ["latex_to_text"]
