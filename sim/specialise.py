"""Bind a closure's float constants into its code and fold the terms they make trivial.

The per-step physics is written once, as readable closures over named constants (inertia
entries, drag coefficients, ...). Many of those constants are 0 or 1 for a given airframe
(diagonal inertia, no quadratic drag). `specialise(fn)` re-compiles `fn` from its own source
with every float-valued (or None) free variable replaced by its literal value, loops over constant
tables of numbers unrolled (their loop variables become literals too), and then simplifies
`x*0 -> 0`, `x*1 -> x`, `x+0 -> x`, `x-0 -> x`, `0-x -> -x`, `if None is not None:` -> (gone),
then drops the statements
left without effect (`x = x`, and unpacking into names never read). Calls of other closures
(free variables bound to Python functions of the same module) in statements
`target = g(args)`, with names, constants or tuples of them as arguments, are inlined when
nothing else uses g and neither function opens a scope of its own (lambda, comprehension,
walrus); any other call is left as it is.
g is folded the same way, its locals renamed, its parameters replaced by the argument
expressions and its final `return` assigned to the target, element by element where both are
tuples, so a chain of stages (an RK4 step) becomes one straight-line function with no calls
and no intermediate tuples (a parameter that only ever appears unpacked, e.g. RK4's input
tuple, is unpacked once: such parameters must be tuples). The result computes the same
numbers for finite inputs (the fold drops NaN/inf propagation through zero terms) at a
fraction of the cost. Non-float free variables (functions, arrays) are left as names.
"""

from __future__ import annotations

import ast
import copy
import inspect
import textwrap
from collections.abc import Callable
from typing import Any


def _is_const(node: ast.AST, value: float) -> bool:
    return (
        isinstance(node, ast.Constant)
        and isinstance(node.value, float | int)
        and not isinstance(node.value, bool)
        and node.value == value
    )


def _is_number(value: object) -> bool:
    return isinstance(value, float | int) and not isinstance(value, bool)


def _is_table(value: object) -> bool:
    """A tuple of equal-length tuples of numbers (a constant loop table)."""
    return (
        isinstance(value, tuple)
        and len(value) > 0
        and all(isinstance(row, tuple) and all(_is_number(v) for v in row) for row in value)
    )


class _Fold(ast.NodeTransformer):
    """Replace constant names by literals, unroll loops over constant tables, and remove
    additive zeros / multiplicative ones."""

    def __init__(self, constants: dict[str, float | None], tables: dict[str, tuple]) -> None:
        self.constants = constants
        self.tables = tables

    def visit_For(self, node: ast.For) -> ast.AST | list[ast.stmt]:
        table = self.tables.get(node.iter.id) if isinstance(node.iter, ast.Name) else None
        target = node.target
        if table is None or node.orelse or not isinstance(target, ast.Tuple):
            self.generic_visit(node)
            return node
        names = [e.id for e in target.elts if isinstance(e, ast.Name)]
        if len(names) != len(target.elts):
            self.generic_visit(node)
            return node
        unrolled: list[ast.stmt] = []
        for row in table:
            inner = _Fold({**self.constants, **dict(zip(names, row))}, self.tables)
            for stmt in node.body:
                result = inner.visit(copy.deepcopy(stmt))
                unrolled.extend(result if isinstance(result, list) else [result])
        return unrolled

    def visit_Name(self, node: ast.Name) -> ast.AST:
        if isinstance(node.ctx, ast.Load) and node.id in self.constants:
            return ast.copy_location(ast.Constant(self.constants[node.id]), node)
        return node

    def visit_Compare(self, node: ast.Compare) -> ast.AST:
        self.generic_visit(node)
        if (
            len(node.ops) == 1
            and isinstance(node.ops[0], ast.Is | ast.IsNot)
            and isinstance(node.left, ast.Constant)
            and isinstance(node.comparators[0], ast.Constant)
        ):
            same = node.left.value is node.comparators[0].value
            return ast.copy_location(ast.Constant(same if isinstance(node.ops[0], ast.Is) else not same), node)
        return node

    def visit_If(self, node: ast.If) -> ast.AST | list[ast.stmt]:
        self.generic_visit(node)
        if isinstance(node.test, ast.Constant) and isinstance(node.test.value, bool):
            return (node.body if node.test.value else node.orelse) or [ast.Pass()]
        return node

    def visit_UnaryOp(self, node: ast.UnaryOp) -> ast.AST:
        self.generic_visit(node)
        if isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant):
            return ast.copy_location(ast.Constant(-node.operand.value), node)
        return node

    def visit_Call(self, node: ast.Call) -> ast.AST:
        self.generic_visit(node)
        if (
            isinstance(node.func, ast.Name)
            and node.func.id == "abs"
            and len(node.args) == 1
            and isinstance(node.args[0], ast.Constant)
        ):
            return ast.copy_location(ast.Constant(abs(node.args[0].value)), node)
        return node

    def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
        self.generic_visit(node)
        left, right = node.left, node.right
        if isinstance(node.op, ast.Mult):
            if _is_const(left, 0.0) or _is_const(right, 0.0):
                return ast.copy_location(ast.Constant(0.0), node)
            if _is_const(left, 1.0):
                return right
            if _is_const(right, 1.0):
                return left
        elif isinstance(node.op, ast.Add):
            if _is_const(left, 0.0):
                return right
            if _is_const(right, 0.0):
                return left
        elif isinstance(node.op, ast.Sub):
            if _is_const(right, 0.0):
                return left
            if _is_const(left, 0.0):
                return ast.copy_location(ast.UnaryOp(op=ast.USub(), operand=right), node)
        return node


def _loaded_names(tree: ast.AST) -> set[str]:
    return {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}


class _Substitute(ast.NodeTransformer):
    """Loads of aliased names become loads of what they alias."""

    def __init__(self, alias: dict[str, str]) -> None:
        self.alias = alias

    def visit_Name(self, node: ast.Name) -> ast.AST:
        if isinstance(node.ctx, ast.Load) and node.id in self.alias:
            return ast.copy_location(ast.Name(self.alias[node.id], ast.Load()), node)
        return node


def _unpacked_names(stmt: ast.stmt) -> tuple[str, list[str]] | None:
    """(source, targets) of `t1, t2, ... = source` with distinct plain names, else None."""
    if not (isinstance(stmt, ast.Assign) and len(stmt.targets) == 1
            and isinstance(stmt.targets[0], ast.Tuple) and isinstance(stmt.value, ast.Name)
            and all(isinstance(e, ast.Name) for e in stmt.targets[0].elts)):
        return None
    names = [e.id for e in stmt.targets[0].elts]
    if len(set(names)) != len(names) or stmt.value.id in names:
        return None
    return stmt.value.id, names


def _only_unpacked_parameters(function: ast.FunctionDef) -> set[str]:
    """Parameters whose every use in the body is as the whole value of `t1, t2, ... = p`
    (never stored, subscripted, passed on or called): unpacking one again gives the same names."""
    params = {a.arg for a in (*function.args.posonlyargs, *function.args.args, *function.args.kwonlyargs)}
    uses = {p: 0 for p in params}
    for node in ast.walk(function):
        if isinstance(node, ast.Name) and node.id in uses:
            uses[node.id] += 1
    unpackings = {p: 0 for p in params}
    for stmt in function.body:
        unpacking = _unpacked_names(stmt)
        if unpacking is not None and unpacking[0] in unpackings:
            unpackings[unpacking[0]] += 1
    return {p for p in params if uses[p] and uses[p] == unpackings[p]}


def _propagate_copies(function: ast.FunctionDef) -> None:
    """In straight-line code, drop copies `a = b` and read b where a was read; a copy is
    written back just before b is reassigned. A repeated unpacking `a1, a2 = u` of a
    parameter used only in such unpackings (`_only_unpacked_parameters`; the earlier targets
    unchanged since) becomes copies too. Precondition: such a parameter is a tuple (an
    iterator would be exhausted by the first unpacking; a list could be changed by a call)."""
    if not all(isinstance(stmt, ast.Assign | ast.Return) for stmt in function.body):
        return
    reunpackable = _only_unpacked_parameters(function)
    alias: dict[str, str] = {}
    unpacked: dict[str, list[str]] = {}  # tuple name -> the names it was unpacked into
    body: list[ast.stmt] = []
    for stmt in function.body:
        stmt = _Substitute(alias).visit(stmt)
        stored = {n.id for n in ast.walk(stmt) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
        for a, b in list(alias.items()):
            if b in stored:
                body.append(ast.Assign([ast.Name(a, ast.Store())], ast.Name(b, ast.Load())))
            if a in stored or b in stored:
                del alias[a]
        for source, names in list(unpacked.items()):
            if source in stored or stored.intersection(names):
                del unpacked[source]
        if (isinstance(stmt, ast.Assign) and len(stmt.targets) == 1
                and isinstance(stmt.targets[0], ast.Name) and isinstance(stmt.value, ast.Name)):
            if stmt.targets[0].id != stmt.value.id:
                alias[stmt.targets[0].id] = stmt.value.id
            continue
        unpacking = _unpacked_names(stmt)
        if unpacking is not None and unpacking[0] in reunpackable:
            source, names = unpacking
            earlier = unpacked.get(source)
            if earlier is not None and len(earlier) == len(names):
                alias.update((a, b) for a, b in zip(names, earlier) if a != b)
                continue
            unpacked[source] = names
        body.append(stmt)
    function.body = body


def _drop_dead_stores(function: ast.FunctionDef) -> None:
    """Remove `x = x`, copies `x = y` and `a, b, c = name` whose targets are never read."""
    used = _loaded_names(function)
    kept = []
    for stmt in function.body:
        if isinstance(stmt, ast.Assign) and len(stmt.targets) == 1 and isinstance(stmt.value, ast.Name):
            target = stmt.targets[0]
            if isinstance(target, ast.Name) and (target.id == stmt.value.id or target.id not in used):
                continue
            if isinstance(target, ast.Tuple) and all(
                isinstance(e, ast.Name) and e.id not in used for e in target.elts
            ):
                continue
        kept.append(stmt)
    function.body = kept


def _fold_closure(fn: Callable[..., Any]) -> tuple[ast.FunctionDef, dict[str, Any]]:
    """The folded FunctionDef of closure `fn` and the non-constant names it needs."""
    code = fn.__code__
    cells = dict(zip(code.co_freevars, fn.__closure__ or ()))
    constants: dict[str, float | None] = {
        name: (None if c.cell_contents is None else float(c.cell_contents))
        for name, c in cells.items()
        if c.cell_contents is None or _is_number(c.cell_contents)
    }
    tables = {name: c.cell_contents for name, c in cells.items() if _is_table(c.cell_contents)}
    others = {name: c.cell_contents for name, c in cells.items() if name not in constants}
    tree = ast.parse(textwrap.dedent(inspect.getsource(fn)))
    tree = _Fold(constants, tables).visit(tree)
    function = tree.body[0]
    assert isinstance(function, ast.FunctionDef)
    return function, others


class _Rename(ast.NodeTransformer):
    """Rename the callee's locals (suffix) and replace its parameters by argument expressions."""

    def __init__(self, local_names: set[str], suffix: str, arguments: dict[str, ast.expr]) -> None:
        self.local_names = local_names
        self.suffix = suffix
        self.arguments = arguments

    def visit_Name(self, node: ast.Name) -> ast.AST:
        if node.id in self.arguments:
            if not isinstance(node.ctx, ast.Load):
                raise ValueError(f"cannot inline: parameter {node.id} is assigned")
            return copy.deepcopy(self.arguments[node.id])
        if node.id in self.local_names:
            return ast.copy_location(ast.Name(node.id + self.suffix, node.ctx), node)
        return node


def _split_tuple_assign(target: ast.expr, value: ast.expr) -> list[ast.stmt] | None:
    """`a, b = (x, y)` as `a = x; b = y` when no target is read by a later element."""
    if not (isinstance(target, ast.Tuple) and isinstance(value, ast.Tuple)
            and len(target.elts) == len(value.elts)
            and all(isinstance(e, ast.Name) for e in target.elts)):
        return None
    for i, element in enumerate(target.elts):
        later = _loaded_names(ast.Tuple(value.elts[i + 1:], ast.Load()))
        if element.id in later:
            return None
    return [ast.Assign([t], v) for t, v in zip(target.elts, value.elts)]


def _assign(target: ast.expr, value: ast.expr) -> list[ast.stmt]:
    return _split_tuple_assign(target, value) or [ast.Assign([target], value)]


def _inline_calls(function: ast.FunctionDef, callees: dict[str, Callable[..., Any]],
                  namespace: dict[str, Any]) -> None:
    """Replace `target = g(args)` (g in callees) by g's folded, renamed body."""
    body: list[ast.stmt] = []
    for stmt in function.body:
        call = stmt.value if isinstance(stmt, ast.Assign) and len(stmt.targets) == 1 else None
        if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Name)
                and call.func.id in callees and not call.keywords):
            body.append(stmt)
            continue
        callee, others = _fold_closure(callees[call.func.id])
        for name, value in others.items():
            if namespace.get(name, value) is not value:
                raise ValueError(f"cannot inline {call.func.id}: name {name} means two things")
            namespace[name] = value
        params = [a.arg for a in callee.args.args]
        if len(params) != len(call.args) or callee.args.vararg or callee.args.kwarg:
            raise ValueError(f"cannot inline {call.func.id}: positional arguments only")
        *inner, last = callee.body
        if not isinstance(last, ast.Return) or last.value is None or any(
            isinstance(n, ast.Return) for stmt_ in inner for n in ast.walk(stmt_)
        ):
            raise ValueError(f"cannot inline {call.func.id}: one final return needed")
        stored = {n.id for n in ast.walk(callee) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
        rename = _Rename(stored - set(params), f"__{len(body)}", dict(zip(params, call.args)))
        for inner_stmt in inner:
            inner_stmt = rename.visit(inner_stmt)
            if isinstance(inner_stmt, ast.Assign) and len(inner_stmt.targets) == 1:
                body.extend(_assign(inner_stmt.targets[0], inner_stmt.value))
            else:
                body.append(inner_stmt)
        body.extend(_assign(stmt.targets[0], rename.visit(last.value)))
    function.body = body


_SCOPED = (ast.Lambda, ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp, ast.NamedExpr,
           ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)


def _pure_argument(node: ast.expr) -> bool:
    """A name, a constant or a tuple of those: safe to copy into every use."""
    if isinstance(node, ast.Tuple):
        return all(_pure_argument(e) for e in node.elts)
    return isinstance(node, ast.Name | ast.Constant)


def _inlinable(function: ast.FunctionDef, name: str, closure: Callable[..., Any], globals_: dict) -> bool:
    """True when every use of `name` in `function` is a top-level `target = name(pure args)` and
    the closure is straight-line code of the same module, without scopes of its own, whose
    free names the caller does not store (anything else stays an ordinary call)."""
    uses = [n for n in ast.walk(function) if isinstance(n, ast.Name) and n.id == name]
    calls = [stmt.value for stmt in function.body
             if isinstance(stmt, ast.Assign) and len(stmt.targets) == 1
             and isinstance(stmt.value, ast.Call) and isinstance(stmt.value.func, ast.Name)
             and stmt.value.func.id == name]
    if len(uses) != len(calls) or not calls or closure.__globals__ is not globals_:
        return False
    if any(c.keywords or not all(_pure_argument(a) for a in c.args) for c in calls):
        return False
    callee, _ = _fold_closure(closure)
    a = callee.args
    if a.vararg or a.kwarg or a.kwonlyargs or a.posonlyargs or a.defaults:
        return False
    if any(isinstance(n, _SCOPED) for stmt in callee.body for n in ast.walk(stmt)):
        return False
    callee_names = {n.id for n in ast.walk(callee) if isinstance(n, ast.Name)}
    callee_local = {n.id for n in ast.walk(callee) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
    free = callee_names - callee_local - {arg.arg for arg in a.args}
    caller_stored = {n.id for n in ast.walk(function) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
    caller_stored |= {arg.arg for arg in function.args.args}
    return not (free & caller_stored)


def specialise(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Return a re-compiled copy of the closure `fn` with its float constants folded in and
    its calls of other closures inlined where that is safe (module docstring, `_inlinable`)."""
    function, others = _fold_closure(fn)
    scoped = any(isinstance(n, _SCOPED) for stmt in function.body for n in ast.walk(stmt))
    callees = {
        name: f for name, f in others.items()
        if inspect.isfunction(f) and f.__closure__ and not scoped
        and _inlinable(function, name, f, fn.__globals__)
    }
    namespace: dict[str, Any] = dict(fn.__globals__)
    namespace.update({k: v for k, v in others.items() if k not in callees})
    _inline_calls(function, callees, namespace)
    if callees:
        _propagate_copies(function)
    _drop_dead_stores(function)
    tree = ast.fix_missing_locations(ast.Module([function], type_ignores=[]))
    exec(compile(tree, filename=f"<specialised {fn.__code__.co_name}>", mode="exec"), namespace)
    folded = namespace[fn.__code__.co_name]
    folded.__doc__ = fn.__doc__
    return folded
