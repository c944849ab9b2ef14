"""Numbers written as arithmetic on the case's ``params`` (``hi: ["4*a", "3*a"]``): a small evaluator that allows
nothing else."""

from __future__ import annotations

import ast
import difflib
import math
import operator

from .schema import ConfigError

_BINOPS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_FUNCS = {
    "sqrt": math.sqrt,
    "sin": math.sin,
    "cos": math.cos,
    "exp": math.exp,
    "tanh": math.tanh,
    "ceil": lambda x: float(math.ceil(x)),
    "floor": lambda x: float(math.floor(x)),
}


def evaluate(expr: str, names: dict[str, float], path: str) -> float:
    """Arithmetic on numbers, ``params`` names, ``pi`` and a few functions; nothing else is allowed."""
    scope = {"pi": math.pi, **names}

    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return float(node.value)  # float arithmetic: 9**9**9 overflows at once instead of running for ever
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            return _BINOPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            return -ev(node.operand) if isinstance(node.op, ast.USub) else ev(node.operand)
        if isinstance(node, ast.Name):
            if node.id not in scope:
                raise ConfigError(
                    f"{path}: '{expr}' is not a number, and '{node.id}' is not a name in params"
                    f"{suggest(node.id, scope)}"
                )
            return scope[node.id]
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _FUNCS:
            return _FUNCS[node.func.id](*[ev(a) for a in node.args])
        raise ConfigError(f"{path}: '{expr}' is not a number or an arithmetic expression of params")

    try:
        value = float(ev(ast.parse(expr, mode="eval")))
    except ConfigError:
        raise
    except SyntaxError:
        raise ConfigError(f"{path}: '{expr}' is not a number or an arithmetic expression of params") from None
    except OverflowError:
        raise ConfigError(f"{path}: '{expr}' is too large a number") from None
    except (ZeroDivisionError, ValueError, TypeError) as err:
        raise ConfigError(f"{path}: '{expr}' cannot be evaluated ({err})") from None
    if not math.isfinite(value):
        raise ConfigError(f"{path}: '{expr}' is not a finite number (it evaluates to {value})")
    return value


def suggest(word: str, choices) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""
