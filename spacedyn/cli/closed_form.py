"""``spacedyn derive`` and ``spacedyn generate``: the closed-form model M(q), V(q, qd), G(q), F(qd) printed as
text or LaTeX, or written as code (Python, C99, MATLAB/Octave).

    spacedyn derive planar_2r --latex
    spacedyn generate robots/panda.yaml --lang c -o build/panda
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from spacedyn.cli.files import check_ancestors
from spacedyn.cli.options import FORMATTER, ROBOT_HELP, load, robot_inputs
from spacedyn.cli.output import PROG, Progress, UserError, clip, quoted, relabel, shown_path, text_table

#: ``derive`` refuses robots with more joints than this unless --force (the Panda takes ~40 s and
#: its V alone expands to ~400,000 operations)
DERIVE_MAX_DOF = 6
#: default ``derive --max-ops``: a term of more operations is summarised instead of printed
DERIVE_MAX_OPS = 2000


def _derive_entries(name, matrix) -> list:
    """(text label, LaTeX label, entry) of each entry ``derive`` prints: the upper triangle of the
    symmetric M, every entry of a vector; indices count from 1."""
    if matrix.cols == 1:
        return [(f"{name}[{i + 1}]", f"{name}_{{{i + 1}}}", matrix[i, 0]) for i in range(matrix.rows)]
    return [(f"{name}[{i + 1},{j + 1}]", f"{name}_{{{i + 1},{j + 1}}}", matrix[i, j])
            for i in range(matrix.rows) for j in range(i, matrix.cols)]


def _summarise(too_big: list, terms: dict, entries: dict, sizes: dict, args) -> None:
    """The table of the terms too large to print: shape, operations, largest entry; and what to do."""
    names = ", ".join(too_big)
    each = " each" if len(too_big) > 1 else ""
    print(f"\n{names}: too large to print (over --max-ops {args.max_ops} operations{each}):\n")
    rows = []
    for name in too_big:
        counts = sizes[name]
        largest = int(np.argmax(counts))
        matrix = terms[name]
        shown = f"{matrix.rows} x {matrix.cols}" + (", upper triangle" if name == "M" else "")
        rows.append([name, shown, str(sum(counts)), f"{entries[name][largest][0]}: {counts[largest]}"])
    print(text_table(["term", "shape", "operations", "largest entry"], rows))
    print(f"\nuse --force to print them anyway, or '{PROG} generate {args.robot} --lang c -o DIR' for "
          "compact code (shared subexpressions)")


def cmd_derive(args) -> int:
    """``spacedyn derive ROBOT [--latex] [--fold] [--force] [--max-ops N]``: print M, V, G (and F)."""
    import sympy as sp

    from spacedyn.algorithms.symbolic import derive

    if args.max_ops < 0:
        raise UserError(f"--max-ops must be at least 0, got {clip(args.max_ops, 30)}")
    robot, _ = load(args.robot)
    n = robot.dof
    if n > DERIVE_MAX_DOF and not args.force:
        raise UserError(
            f"{robot.name} has {n} joints: its closed-form M, V, G expand to hundreds of thousands of operations "
            f"(the Panda's V alone ~400,000; deriving takes about a minute), far too large to read. Use "
            f"'{PROG} generate' for compact code, or --force to derive and print anyway")
    with Progress(f"deriving the closed-form model of {robot.name}"):
        model = derive(robot, fold=args.fold)
    terms = {"M": model.M, "V": model.V, "G": model.G}
    if any(x != 0 for x in model.F):
        terms["F"] = model.F
    entries = {name: _derive_entries(name, matrix) for name, matrix in terms.items()}
    sizes = {name: [sp.count_ops(expr) for _, _, expr in rows] for name, rows in entries.items()}
    joint_names = {s.name for s in (*model.q, *model.qd, *model.qdd)}
    symbols = sorted({s.name for m in terms.values() for s in m.free_symbols} - joint_names)
    kept = "parameters folded in" if args.fold or not symbols else f"parameters as symbols: {', '.join(symbols)}"
    print(f"{robot.name}: tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext; joint variables q1..q{n}, "
          f"qd1..qd{n}, qdd1..qdd{n}; {kept}")
    too_big = [] if args.force else [name for name in terms if sum(sizes[name]) > args.max_ops]
    if too_big:
        _summarise(too_big, terms, entries, sizes, args)
    for name in terms:
        if name in too_big:
            continue
        print()
        if name == "M":
            print("M is symmetric (M[j,i] = M[i,j]): its upper triangle, row by row")
        for label, latex_label, expr in entries[name]:
            if args.latex:
                print(f"{latex_label} = {model.latex(expr)}")
            else:
                print(f"{label} = {sp.sstr(expr)}")
    return 0


def cmd_generate(args) -> int:
    """``spacedyn generate ROBOT --lang LANG -o DIR [options]``: write the code, print what was written."""
    from spacedyn.backends.codegen import generate
    from spacedyn.core.safeio import OutputFileError

    text = str(args.output)
    if not text:
        raise UserError("-o: the path is empty (give the output folder)")
    if "\0" in text:
        raise UserError(f"-o {quoted(text)}: a path cannot contain a NUL character")
    check_ancestors(Path(text).parent, text)
    robot, _ = load(args.robot)
    parameters = None
    if args.parameters:
        parameters = True if args.parameters.strip().lower() == "all" else \
            [p for p in re.split(r"[,\s]+", args.parameters) if p]
    with Progress(f"generating {args.lang} code for {robot.name}"):
        code = generate(robot, args.lang, parameters=parameters or False, prefix=args.prefix,
                        regressor=args.regressor)
    with Progress(f"writing {shown_path(args.output)}"):
        try:  # the generated files never replace the robot file they come from
            paths = code.write(args.output, inputs=robot_inputs(args.robot))
        except OutputFileError as exc:
            raise relabel(exc, args.output) from None
        except (FileExistsError, NotADirectoryError) as exc:
            if exc.errno is not None:  # from the system (not the generator's own refusal): name the reason
                raise UserError(f"{shown_path(args.output)}: cannot write ({exc.strerror or exc})") from None
            raise UserError(str(exc)) from None
        except OSError as exc:
            raise UserError(f"{shown_path(args.output)}: cannot write ({exc.strerror or exc})") from None
    ops = code.operations
    kept = code.program.parameters
    print(f"{robot.name}: {args.lang} code in {shown_path(args.output)}"
          + (f"; parameters kept as inputs: {', '.join(kept)}" if kept else "; every parameter folded in"))
    for path in paths:
        print(f"  {shown_path(path)}  ({len(code.files[path.name].splitlines())} lines)")
    print("operations after sharing and folding: " + ", ".join(
        f"{'tau with f_ext' if k == 'tau_f' else k} {v}" for k, v in ops.items()))
    return 0


def register(sub) -> None:
    """Add ``derive`` and ``generate`` to the command line's subparsers."""
    p = sub.add_parser("derive", formatter_class=FORMATTER, help="print the closed-form M, V, G",
                       description="Derive and print the closed-form mass matrix M(q), centrifugal/Coriolis "
                                   "torques V(q, qd) and gravity torques G(q) (and F(qd) when the robot has "
                                   "friction), one entry a line (M[1,1] = ..., the upper triangle of the "
                                   "symmetric M; V[1] = ..., G[1] = ...), every named parameter a symbol "
                                   "(a gravity preset's g too) and the file's decimals as exact fractions "
                                   "(0.4 is 2/5). Size guard: robots with more than "
                                   f"{DERIVE_MAX_DOF} joints are refused, and a term (M, V, G or F) of more than "
                                   "--max-ops operations is summarised while the others are printed, unless "
                                   "--force.",
                       epilog="examples:\n  spacedyn derive planar_2r\n  spacedyn derive planar_2r --latex\n"
                              "  spacedyn derive puma560 --fold --force > puma560_model.txt")
    p.add_argument("robot", help=ROBOT_HELP)
    p.add_argument("--latex", action="store_true", help="print LaTeX instead of text (M_{1,1} = ...)")
    p.add_argument("--fold", action="store_true", help="substitute the parameters' values")
    p.add_argument("--force", action="store_true", help="derive and print whatever the size")
    p.add_argument("--max-ops", type=int, default=DERIVE_MAX_OPS,
                   help="summarise a term (M, V, G or F) of more than this many operations instead of printing it "
                        f"(default {DERIVE_MAX_OPS})")
    p.set_defaults(handler=cmd_derive)

    p = sub.add_parser("generate", formatter_class=FORMATTER, help="write dynamics functions in Python, C or Octave",
                       description="Generate tau(q, qd, qdd[, f_ext]), M(q), V(q, qd), G(q), F(qd), the tool pose "
                                   "and the Jacobian as Python (numpy), C99 (a header and a source, libm only) or "
                                   "MATLAB/Octave (.m files) into a folder. The files are written to a temporary "
                                   "folder and moved in, so an error never leaves half-written output; files "
                                   "that spacedyn did not generate are never overwritten.",
                       epilog="examples:\n"
                              "  spacedyn generate robots/panda.yaml --lang c -o build/panda\n"
                              "  spacedyn generate planar_2r --lang octave -o matlab/ --parameters m2,L2\n"
                              "  spacedyn generate puma560 --lang python -o src/ --prefix puma")
    p.add_argument("robot", help=ROBOT_HELP)
    p.add_argument("--lang", required=True, choices=("python", "c", "octave"), help="language")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output folder (created if missing)")
    p.add_argument("--parameters", metavar="NAMES", help="named parameters to keep as function inputs: "
                                                         "comma-separated names, or 'all' (default: fold every "
                                                         "value in)")
    p.add_argument("--prefix", help="name of the functions and files (default: the robot's name)")
    p.add_argument("--regressor", action="store_true",
                   help="also write Y(q, qd, qdd), the dynamic regressor: tau - F = Y pi (n x 10n; pi per link "
                        "XX XY XZ YY YZ ZZ MX MY MZ M, inertia about the link frame origin)")
    p.set_defaults(handler=cmd_generate)
