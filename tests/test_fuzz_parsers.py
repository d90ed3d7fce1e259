"""Issue 9: property tests (hypothesis, derandomized in conftest.py) over what olpsim parses.

- ``cell.toml``: any TOML-shaped dict gives a CellConfig or an InputError that names a key of
  the dict (one line); never another exception. The same for any bytes in a cell.toml file.
- the RAPID reader and the JBI validator/reader of olpsim/codegen: any text (random, or an
  emitted golden program mutated line by line) gives a result or their own InputError subclass
  naming the line; never another exception.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

from _mutate import lines_mutated
from hypothesis import example, given, settings
from hypothesis import strategies as st

from olpsim.codegen.inform.jbi import JbiError, check_jbi, validate_jbi
from olpsim.codegen.inform.reader import read_inform
from olpsim.codegen.model import ProgramReadError
from olpsim.codegen.rapid.reader import read_rapid
from olpsim.errors import InputError
from olpsim.scene._tables import _key_text
from olpsim.scene.config import CellConfig, config_from_dict, load_config

from _robots import ALL

ROOT = Path(__file__).resolve().parent.parent
GOLDEN_MOD = (ROOT / "tests" / "golden" / "PICKPLACE.mod").read_text(encoding="ascii")
GOLDEN_JBI = (ROOT / "tests" / "golden" / "OBSTPATH.JBI").read_bytes().decode("ascii")

# ---------------------------------------------------------------- cell.toml

SCHEMA = {  # the keys config.py knows, so that random values reach every getter
    "robot": None, "expect": None,
    "program": {"name": None, "languages": None, "cycles": None, "frame": None},
    "motion": {"joint_speed_pct": None, "linear_speed_mm_s": None, "zone": None, "home_deg": None,
               "approach_mm": None, "retract_mm": None, "step": None, "approach": None, "retract": None,
               "steps": {"1": None, "2": None, "x": None}},
    "operations": {"A": {"kind": None, "do": None, "value": None, "wait_s": None, "wait_di": None,
                         "wait_di_value": None},
                   "C": {"kind": None, "do": None}, "a": {"do": None}},
    "tool": {"name": None, "xyz_mm": None, "rpy_deg": None, "quat_wxyz": None, "mass_kg": None, "cog_mm": None,
             "grasp_tolerance_mm": None},
    "verify": {"clearance_mm": None, "tracking_mm": None, "tracking_deg": None,
               "singularity": {"wrist_deg": None, "elbow_deg": None, "shoulder_mm": None}},
    "path": {"chord_tol_mm": None, "max_step_mm": None},
    "risk": {"max_deg_per_mm": None, "step_mm": None, "step_deg": None},
    "mesh": {"deviation_mm": None, "angle_deg": None},
}

GOOD_WORDS = [*ALL, "pass", "fail", "fail:collision", "OLPSIM", "rapid", "inform",
              "fine", "joint", "linear", "grasp", "release", "io", "frame_table", "gripper"]

numbers = st.one_of(
    st.integers(min_value=-5, max_value=400),
    st.integers(),  # unbounded: also far beyond a float
    st.just(10 ** 400), st.just(-(10 ** 400)),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, 0.0, -0.0, 1e-300, 1e308, -1e308, 5e-324, 100, 100.0, 32767, 32768]),
)
scalars = st.one_of(
    numbers, st.booleans(),
    st.text(max_size=12), st.sampled_from(GOOD_WORDS),
    st.dates(), st.datetimes(), st.times(),
)
toml_values = st.recursive(
    scalars,
    lambda kids: st.one_of(st.lists(kids, max_size=7), st.dictionaries(st.text(max_size=6), kids, max_size=4)),
    max_leaves=12,
)


def _from_schema(schema: dict):
    """Dicts holding some of the schema's keys (sub-tables recursively), random values, and stray keys."""
    fields = {k: (toml_values if v is None else st.one_of(_from_schema(v), toml_values)) for k, v in schema.items()}
    return st.builds(
        lambda known, extra: {**extra, **known},
        st.fixed_dictionaries({}, optional=fields),
        st.dictionaries(st.text(max_size=8), toml_values, max_size=2),
    )


def _keys(d, out=None) -> set:
    out = set() if out is None else out
    if isinstance(d, dict):
        for k, v in d.items():
            out.add(str(k))
            _keys(v, out)
    elif isinstance(d, list):
        for v in d:
            _keys(v, out)
    return out


def _check_config(d: dict, where: str = "fuzz.toml") -> None:
    try:
        cfg = config_from_dict(d, where)
    except InputError as e:
        msg = str(e)
        assert msg.startswith(where), msg
        assert "\n" not in msg and "\r" not in msg, msg
        names = _keys(d)
        assert any(_key_text(k) in msg for k in names), msg
    else:
        assert isinstance(cfg, CellConfig)
        assert 0.01 <= cfg.motion.joint_speed_pct <= 100 and cfg.motion.linear_speed_mm_s >= 0.1
        assert 1 <= cfg.cycles <= 32767
        assert all(math.isfinite(float(v)) for v in cfg.tool.T_F_T.ravel())


@given(_from_schema(SCHEMA))
def test_cell_toml_dicts_give_a_config_or_an_error_naming_a_key(d):
    _check_config(d)


@given(st.dictionaries(st.text(max_size=10), toml_values, max_size=6))
def test_random_top_level_dicts(d):
    _check_config(d)


def test_the_fuzzer_reaches_valid_configs_too():
    """A property that only ever saw errors would prove little: valid dicts pass the same check."""
    _check_config({})
    _check_config({"robot": "motoman_mh5", "program": {"cycles": 32767, "languages": ["inform"]},
                   "motion": {"zone": 10, "steps": {"2": "linear"}},
                   "tool": {"quat_wxyz": [1e308, 1e308, 0, 0]}})


_tmp = Path(tempfile.mkdtemp(prefix="olpsim_fuzz_toml_"))


@settings(max_examples=150)
@given(st.one_of(
    st.binary(max_size=200),
    st.text(max_size=200).map(lambda s: s.encode("utf-8", "surrogatepass")),
    st.lists(st.sampled_from(['robot = "ur5"\n', "[motion]\n", "joint_speed_pct = 1e999\n", "cycles = -1\n",
                              "[program]\n", 'name = "X"\n', "[[tool]]\n", "x = [1, 2,\n", "= 3\n", "\x00\n",
                              "home_deg = [0,0,0,0,0,0]\n", "[operations.A]\n", "do = 99999999999999999999\n"]),
             max_size=8).map(lambda ls: "".join(ls).encode()),
))
def test_any_bytes_in_cell_toml(data):
    p = _tmp / "cell.toml"
    p.write_bytes(data)
    try:
        cfg = load_config(p)
    except InputError as e:
        assert str(e).startswith(str(p)) and "\n" not in str(e), str(e)
    else:
        assert isinstance(cfg, CellConfig)


# ---------------------------------------------------------------- program readers

def _lines_mutated(text: str, sep: str):
    """A golden program with a few lines deleted, duplicated, swapped, cut, or their numbers replaced."""
    return lines_mutated(text.split(sep), ["", "-", ".", "..", "1.2.3", "E", "1E+400", "nan", "9" * 5000, "0", "-0",
                                           "[", "]", "[[", "\"", ";", "\\", "\x00", "ü", "\u2028", "\r", "\n"], sep)


def _rapid_ok(text: str) -> None:
    try:
        prog = read_rapid(text, "M.mod")
    except ProgramReadError as e:
        assert "\n" not in str(e) and "\r" not in str(e) and str(e).startswith("M.mod"), str(e)
    else:
        assert prog.name


@settings(max_examples=300)
@given(_lines_mutated(GOLDEN_MOD, "\r\n"))
def test_rapid_reader_on_mutated_programs(text):
    _rapid_ok(text)


@given(st.text(max_size=300))
def test_rapid_reader_on_random_text(text):
    _rapid_ok(text)
    _rapid_ok("MODULE M\r\n" + text)
    _rapid_ok("MODULE M\r\n  PROC main()\r\n" + text + "\r\n  ENDPROC\r\nENDMODULE\r\n")


def test_rapid_reader_reads_the_golden_program():
    assert read_rapid(GOLDEN_MOD).name == "PICKPLACE"


def _jbi_ok(text: str) -> None:
    problems = validate_jbi(text)
    assert isinstance(problems, list) and all(isinstance(p, str) for p in problems)
    try:
        job = check_jbi(text)
    except JbiError as e:
        assert problems, "check_jbi refused a job validate_jbi found no problem in"
        assert str(e)
    else:
        assert not problems and job is not None
        try:
            read_inform(text)
        except ProgramReadError as e:
            assert str(e).startswith("JOB.JBI:"), str(e)  # file:line


@settings(max_examples=300)
@given(_lines_mutated(GOLDEN_JBI, "\r\n"))
@example(GOLDEN_JBI.replace("///NPOS ", "///NPOS " + "9" * 5000, 1))  # validate_jbi raised ValueError
@example(GOLDEN_JBI.replace("\r\nC00000=", "\r\nC" + "0" * 5000 + "=", 1))
def test_jbi_validator_on_mutated_jobs(text):
    _jbi_ok(text)


@given(st.text(max_size=300))
def test_jbi_validator_on_random_text(text):
    _jbi_ok(text)
    _jbi_ok("/JOB\r\n//NAME X\r\n" + text)


def test_jbi_validator_accepts_the_golden_job():
    assert validate_jbi(GOLDEN_JBI) == []


# statement by statement: each branch of the readers with hostile numbers and brackets

num_text = st.one_of(
    st.sampled_from(["", "-", ".", "..", "1.2.3", "E", "1E+400", "-1E-400", "1e5", "nan", "inf", "0", "-0", "+",
                     "9" * 5000, "0.500", "1.", ".5", "E5", "--1", "1-2", "\u0663"]),
    st.from_regex(r"[-+0-9.Ee]{1,12}", fullmatch=True),
    st.from_regex(r"[0-9]{1,6}", fullmatch=True),
)
aggregate = st.recursive(
    st.one_of(num_text, st.sampled_from(["TRUE", "FALSE", '"x"', '"', ",", "[", "]", ""])),
    lambda kids: st.lists(kids, max_size=5).map(lambda xs: "[" + ",".join(xs) + "]"),
    max_leaves=10,
) | st.sampled_from(["[", "[[", "[1,", "[1,2", "[" * 3000 + "]" * 3000, "[1]]", "]"])
RAPID_STATEMENTS = [
    "WaitTime {n};", "WaitDI di_1, 1\\MaxTime:={n};", "MoveL p10, v100\\T:={n}, fine, tool0\\WObj:=wobj0;",
    "MoveC p10, p20, v100, z{n}, tool0\\WObj:=wobj0;", "FOR i FROM 1 TO {n} DO", "SetDO do_1, {n};",
]


@given(st.sampled_from(RAPID_STATEMENTS), num_text)
@example("WaitTime {n};", "1.2.3")  # float() of it raised ValueError (found by this test)
@example("MoveL p10, v100\\T:={n}, fine, tool0\\WObj:=wobj0;", ".")
@example("FOR i FROM 1 TO {n} DO", "9" * 5000)  # int() of 5000 digits raised ValueError
def test_rapid_statements_with_hostile_numbers(template, n):
    body = template.replace("{n}", n)
    _rapid_ok(f"MODULE M\r\n  PROC main()\r\n    {body}\r\n  ENDPROC\r\nENDMODULE\r\n")


@given(st.sampled_from(["robtarget", "jointtarget", "speeddata", "zonedata", "tooldata", "wobjdata"]), aggregate)
@example("robtarget", "[")  # IndexError (found by this test)
@example("robtarget", "[1,")
@example("robtarget", "[" * 3000 + "]" * 3000)  # RecursionError
def test_rapid_declarations_with_hostile_aggregates(kind, agg):
    storage = "PERS" if kind in ("tooldata", "wobjdata") else "CONST"
    _rapid_ok(f"MODULE M\r\n  {storage} {kind} x := {agg};\r\n  PROC main()\r\n  ENDPROC\r\nENDMODULE\r\n")


JBI_STATEMENTS = ["MOVJ C00000 VJ={n}", "MOVL C00000 V={n} PL={n}", "TIMER T={n}", "SET I000 {n}",
                  "JUMP *L1 IF I000<{n}", "WAIT IN#({n})=ON T={n}", "DOUT OT#({n}) ON", "*L{n}", "INC I{n}"]


@given(st.sampled_from(JBI_STATEMENTS), num_text)
@example("SET I000 {n}", "9" * 5000)  # the reader: int() of 5000 digits raised ValueError
@example("JUMP *L1 IF I000<{n}", "9" * 5000)
@example("DOUT OT#({n}) ON", "9" * 5000)
def test_jbi_statements_with_hostile_numbers(template, n):
    line = template.replace("{n}", n)
    lines = GOLDEN_JBI.split("\r\n")
    i = lines.index("NOP") + 1
    _jbi_ok("\r\n".join(lines[:i] + [line] + lines[i:]))
