"""Hostile YAML and ``--set`` input ends in one config error line, fast (issue 11 item 3).

Each case once through :func:`load_yaml` / :func:`parse_set_option`, then a hypothesis
corpus of structurally hostile documents (aliases, merges, depth, control bytes, huge
scalars) that must each end in data or a :class:`ConfigError` within a wall-clock bound.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from npmdm_cli.config import limits
from npmdm_cli.config.errors import ConfigError, short_repr
from npmdm_cli.config.overrides import apply_override, parse_scalar, parse_set_option
from npmdm_cli.config.yaml import load_yaml

#: Seconds one hostile document may take to be refused (the bound of issue 11: "a second
#: or two"; measured well below 0.1 s each on a loaded 2-core machine).
BOUND_S = 2.0

# The classic 342-byte "billion laughs": 9 levels of 10 aliases each, 10^9 strings.
BILLION_LAUGHS = "\n".join(
    ['a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    + [
        f"{chr(ord('a') + i)}: &{chr(ord('a') + i)} [{','.join(['*' + chr(ord('a') + i - 1)] * 9)}]"
        for i in range(1, 9)
    ]
    + ["duration_s: *i"]
)


def refuse(tmp_path: Path, text: str | bytes) -> list[str]:
    """Write ``text`` as a config; assert load_yaml refuses it quickly; return the lines."""
    path = tmp_path / "hostile.yaml"
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    start = time.perf_counter()
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert time.perf_counter() - start < BOUND_S
    for line in info.value.problems:
        assert "\n" not in line and len(line) < 400
    return info.value.problems


def test_billion_laughs_fails_fast(tmp_path):
    assert len(BILLION_LAUGHS.encode()) < 700
    (line,) = refuse(tmp_path, BILLION_LAUGHS)
    assert "expands to more than 100,000 nodes" in line


def test_many_aliases_are_refused(tmp_path):
    text = "a: &a 1\nb: [" + ", ".join(["*a"] * (limits.MAX_ALIASES + 1)) + "]\n"
    (line,) = refuse(tmp_path, text)
    assert f"more than {limits.MAX_ALIASES} aliases" in line


def test_merge_key_expansion_is_bounded(tmp_path):
    rows = ["a0: &a0 {k: 1}"]
    for i in range(1, 8):
        rows.append(f"a{i}: &a{i} {{<<: [{', '.join([f'*a{i - 1}'] * 9)}]}}")
    (line,) = refuse(tmp_path, "\n".join(rows) + "\n")
    assert "more than" in line  # aliases or expanded nodes, both bounded


@pytest.mark.parametrize("depth", [limits.MAX_DEPTH + 1, 1000, 30_000])
def test_deep_nesting_is_refused(tmp_path, depth):
    (line,) = refuse(tmp_path, "a: " + "[" * depth + "]" * depth + "\n")
    assert f"nested deeper than {limits.MAX_DEPTH} levels" in line


def test_deep_block_nesting_is_refused(tmp_path):
    text = "".join("  " * i + f"k{i}:\n" for i in range(200))
    (line,) = refuse(tmp_path, text)
    assert "nested deeper" in line


def test_nesting_through_aliases_is_bounded(tmp_path):
    rows = ["a0: &a0 [[[[[[[[[[1]]]]]]]]]]"]
    rows += [f"a{i}: &a{i} [[[[[[[[[[*a{i - 1}]]]]]]]]]]" for i in range(1, 6)]
    (line,) = refuse(tmp_path, "\n".join(rows) + "\n")
    assert "nested deeper" in line


def test_oversized_document_is_refused(tmp_path):
    text = "a: 1\n" + "# padding\n" * (limits.MAX_DOCUMENT_BYTES // 10 + 1)
    (line,) = refuse(tmp_path, text)
    assert line.endswith(f"config larger than {limits.MAX_DOCUMENT_BYTES:,} bytes")


@pytest.mark.parametrize("char", ["\x00", "\x07", "\x1b", "\x7f", "\x0b"])
@pytest.mark.parametrize("where", ["comment", "value", "key"])
def test_control_characters_are_refused(tmp_path, char, where):
    text = {
        "comment": f"a: 1\n# note {char} here\n",
        "value": f"a: 1\nname: x{char}y\n",
        "key": f"a: 1\nna{char}me: x\n",
    }[where]
    (line,) = refuse(tmp_path, text)
    assert line.endswith(
        f":2: control character U+{ord(char):04X} at column {text.split(chr(10))[1].index(char) + 1} (remove it)"
    )


def test_c1_and_noncharacters_are_yaml_errors(tmp_path):
    (line,) = refuse(tmp_path, "a: '\x85\x9b'\nb: \ufffe\n")
    assert "YAML syntax error" in line


def test_huge_integer_is_refused(tmp_path):
    (line,) = refuse(tmp_path, "seed: " + "9" * 5000 + "\n")
    assert "an integer of 5000 digits" in line


def test_huge_scalar_is_shown_bounded(tmp_path):
    (line,) = refuse(tmp_path, "a: !!bool " + "x" * 60_000 + "\n")
    assert "is not a boolean" in line and len(line) < 300


def test_huge_duplicate_key_is_shown_bounded(tmp_path):
    key = "k" * 1000  # PyYAML allows simple keys of up to 1024 characters
    (line,) = refuse(tmp_path, f"{key}: 1\n{key}: 2\n")
    assert "duplicate key" in line and len(line) < 300


def test_short_repr_of_a_shared_structure_is_cheap():
    inner: list = ["lol"] * 10
    for _ in range(9):
        inner = [inner] * 10  # 10^10 leaves, 100 list objects
    start = time.perf_counter()
    text = short_repr(inner)
    assert time.perf_counter() - start < 0.1
    assert len(text) <= limits.REPR_LIMIT


@pytest.mark.parametrize("char", ["\x00", "\x07", "\x1b"])
def test_set_control_characters_are_refused(char):
    with pytest.raises(ConfigError) as info:
        parse_set_option(f"name=a{char}b")
    assert info.value.problems == [
        f"--set {'name=a' + char + 'b'!r}: control character U+{ord(char):04X} (remove it)"
    ]


def test_set_too_long_is_refused():
    with pytest.raises(ConfigError, match="longer than 65,536 characters"):
        parse_set_option("name=" + "x" * limits.MAX_SET_CHARS)


def test_set_value_aliases_are_bounded():
    value = "[" + ", ".join(["&a [1]"] + ["*a"] * (limits.MAX_ALIASES + 1)) + "]"
    with pytest.raises(ConfigError, match="more than 100 aliases"):
        parse_scalar(value)


def test_set_index_out_of_range_names_the_argument():
    data = {"controllers": ["pi_sfc", "dfmrac"]}
    with pytest.raises(ConfigError) as info:
        apply_override(data, "controllers.99.gains", "[1]")
    assert info.value.problems == [
        "--set controllers.99.gains: index 99 is out of range for controllers (length 2)"
    ]


def test_many_problems_are_capped():
    error = ConfigError([f"c.yaml:{i}: x: bad" for i in range(1000)])
    assert len(error.problems) == 20
    assert error.problems[-1] == "... and 981 more problems"


# --------------------------------------------------------------------------------------
# A corpus of structurally hostile documents
# --------------------------------------------------------------------------------------

_names = st.sampled_from(["a", "b", "c", "duration_s", "reference", "<<"])
_scalars = st.one_of(
    st.sampled_from(["1", "1e-9", "true", "null", "~", "'x'", '"\\x00"', ".inf", "-0"]),
    st.integers(min_value=1, max_value=6000).map(lambda n: "9" * n),
    st.integers(min_value=1, max_value=60_000).map(lambda n: "x" * n),
    st.sampled_from(["\x00", "\x07", "\x1b", "\t", "\x85"]).map(lambda c: f"v{c}v"),
)


@st.composite
def hostile_documents(draw) -> str:
    """Anchors, aliases, merges, flow nesting and odd scalars, mixed."""
    rows = []
    anchors: list[str] = []
    for i in range(draw(st.integers(1, 12))):
        kind = draw(st.sampled_from(["scalar", "list", "aliases", "merge", "deep", "comment"]))
        key = f"{draw(_names)}{i}"
        if kind == "scalar":
            rows.append(f"{key}: {draw(_scalars)}")
        elif kind == "list":
            rows.append(f"{key}: &n{i} [{', '.join(draw(st.lists(_scalars, max_size=5)))}]")
            anchors.append(f"n{i}")
        elif kind == "aliases" and anchors:
            refs = draw(st.lists(st.sampled_from(anchors), min_size=1, max_size=60))
            rows.append(f"{key}: &n{i} [{', '.join('*' + r for r in refs)}]")
            anchors.append(f"n{i}")
        elif kind == "merge" and anchors:
            refs = draw(st.lists(st.sampled_from(anchors), min_size=1, max_size=20))
            rows.append(f"{key}: &n{i} {{<<: [{', '.join('*' + r for r in refs)}], k: 1}}")
            anchors.append(f"n{i}")
        elif kind == "deep":
            depth = draw(st.integers(1, 3000))
            rows.append(f"{key}: " + "[" * depth + "]" * depth)
        else:
            rows.append(f"# {draw(_scalars)}")
    return "\n".join(rows) + "\n"


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(text=hostile_documents())
def test_hostile_corpus_ends_in_data_or_one_line_errors(tmp_path, text):
    path = tmp_path / "corpus.yaml"
    path.write_text(text, encoding="utf-8")
    start = time.perf_counter()
    try:
        load_yaml(path)
    except ConfigError as exc:
        assert exc.problems
        assert all("\n" not in line and len(line) < 1000 for line in exc.problems)
    assert time.perf_counter() - start < BOUND_S
