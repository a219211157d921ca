"""Configuration strings that read as Python (the RL Zoo's ``policy_kwargs`` and ``normalize``), parsed
into data, never evaluated.

``parse("dict(net_arch=[64, 64], activation_fn=nn.Tanh)")`` walks the expression's syntax tree and
admits only literals (numbers, strings, booleans, None, a leading minus), lists, tuples, dicts with
literal keys, ``dict(key=value, ...)``, and the names of an allow-list (``nn.<activation>`` for
torch's activation classes, given back as the class). Anything else, a call, an attribute or a
name outside it, is a ``ConfigError`` naming the key and what is allowed: a config string can
never run code.
"""

from __future__ import annotations

import ast
from typing import Any

from pba_bench.errors import ConfigError

# torch.nn's activation modules that a policy's activation_fn may name
ACTIVATIONS = ("ReLU", "Tanh", "ELU", "LeakyReLU", "SELU", "GELU", "SiLU", "Sigmoid", "Softplus", "Identity")
ALLOWED = "literals, [...], (...), {...}, dict(key=value, ...) and " + ", ".join(f"nn.{a}" for a in ACTIVATIONS)


def _name(dotted: str) -> Any:
    """The object an allowed name stands for (``nn.ReLU`` -> ``torch.nn.ReLU``)."""
    import torch.nn as nn

    return getattr(nn, dotted.removeprefix("nn."))


def _value(node: ast.AST, text: str, key: str) -> Any:
    def refuse(what: str) -> ConfigError:
        return ConfigError(f"{key}={text!r} is not allowed: {what}; allowed: {ALLOWED}")

    if isinstance(node, ast.Constant) and (node.value is None or isinstance(node.value, (bool, int, float, str))):
        return node.value
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)) and \
            isinstance(node.operand, ast.Constant) and isinstance(node.operand.value, (int, float)) and \
            not isinstance(node.operand.value, bool):
        return -node.operand.value if isinstance(node.op, ast.USub) else node.operand.value
    if isinstance(node, ast.List):
        return [_value(e, text, key) for e in node.elts]
    if isinstance(node, ast.Tuple):
        return tuple(_value(e, text, key) for e in node.elts)
    if isinstance(node, ast.Dict):
        if any(k is None for k in node.keys):
            raise refuse("** unpacking")
        keys = [_value(k, text, key) for k in node.keys]
        if not all(isinstance(k, (str, int, float, bool)) or k is None for k in keys):
            raise refuse("a dict key that is not a literal")
        return dict(zip(keys, (_value(v, text, key) for v in node.values)))
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict":
        if node.args or any(k.arg is None for k in node.keywords):
            raise refuse("dict(...) takes key=value arguments only")
        return {k.arg: _value(k.value, text, key) for k in node.keywords}
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "nn" and \
            node.attr in ACTIVATIONS:
        return _name(f"nn.{node.attr}")
    raise refuse(f"{ast.unparse(node)!r} is not a literal or an allowed name")


def parse(text: str, key: str) -> Any:
    """The data ``text`` denotes (see the module docstring); ``ConfigError`` naming ``key`` otherwise."""
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError:
        raise ConfigError(f"{key}={text!r} is not allowed: not a Python literal; allowed: {ALLOWED}") from None
    return _value(tree.body, text, key)
