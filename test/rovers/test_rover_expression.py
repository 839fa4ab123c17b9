"""Safe arithmetic of template expressions."""

from __future__ import annotations

import math

import pytest

from rot_ros.errors import ConfigError
from rot_ros.rovers.expression import evaluate


def test_arithmetic_follows_python_precedence():
    assert evaluate("2 + 3 * 4 ** 2", {}) == 50.0
    assert evaluate("-(a - b) / 2", {"a": 1.0, "b": 4.0}) == 1.5
    assert evaluate("2 ** -1", {}) == 0.5
    assert evaluate("pi / 2", {}) == pytest.approx(math.pi / 2)
    assert evaluate(" 7 ", {}) == 7.0


@pytest.mark.parametrize("text", [
    "__import__('os').system('true')", "a.real", "abs(a)", "a if a else 1", "[a]", "a < 1",
    "'text'", "True", "a // 2", "lambda: 1",
])
def test_anything_but_arithmetic_is_rejected(text):
    with pytest.raises(ConfigError):
        evaluate(text, {"a": 1.0})


def test_errors_say_what_is_wrong():
    with pytest.raises(ConfigError, match=r"unknown name 'radius'; known: pi, wheel_radius"):
        evaluate("radius * 2", {"wheel_radius": 0.1})
    with pytest.raises(ConfigError, match="not valid arithmetic"):
        evaluate("1 +", {})
    with pytest.raises(ConfigError, match="no finite"):
        evaluate("1 / (a - a)", {"a": 2.0})
    with pytest.raises(ConfigError, match="no finite"):
        evaluate("10 ** 1000", {})
    with pytest.raises(ConfigError, match="no finite real"):
        evaluate("(-8) ** 0.5", {})
    with pytest.raises(ConfigError, match="longer than"):
        evaluate("1+" * 300 + "1", {})
