#!/usr/bin/env python3
"""Flattens a javelin model (TOML format 1, docs/models.md) into the plain text the C yardstick reads.

    python3 benches/yardstick/flatten.py models/apollo-men-800.toml > apollo-men-800.flat

The C program (benches/yardstick/javelin.c) has no TOML parser: it reads one `key value` line a field, in a
fixed order, then each table as `table AIRSPEED_MPS ROWS` followed by that many `point ALPHA_DEG CL CD CM`
lines. Numbers are written with Python's repr, the shortest decimal that reads back as the same double, so
the C sees the very numbers the program reads. The model is not checked here beyond what the flattening
needs (the program's own reader, src/table.rs, is the judge of a model); a missing field or a malformed
table is an error that names the file and the field, with exit status 1.
"""

import sys
import tomllib

JAVELIN = ["mass_kg", "length_m", "cg_from_tip_m", "pitch_inertia_kgm2"]
AERO = ["reference_area_m2", "reference_length_m", "moment_reference_from_tip_m"]


class Bad(Exception):
    """A problem with the model file: the field and what was expected."""


def as_number(v, field):
    """`v` as a float, or an error naming `field`."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise Bad(f"{field}: expected a number, found {v!r}")
    return float(v)


def number(table, key, where, default=None):
    """The number at `key` of `table` (a TOML table called `where` in messages)."""
    if key not in table:
        if default is not None:
            return default
        raise Bad(f"{where}.{key}: missing (a number is expected)")
    return as_number(table[key], f"{where}.{key}")


def flatten(model):
    """The flat text of a parsed model file."""
    if model.get("format") != 1:
        raise Bad(f"format: expected 1, found {model.get('format')!r}")
    javelin, aero = model.get("javelin"), model.get("aero")
    if not isinstance(javelin, dict) or not isinstance(aero, dict):
        raise Bad("[javelin] and [aero]: both tables are needed")
    name = str(javelin.get("name", "")).replace("\n", " ")
    lines = [f"name {name}"]
    lines += [f"{k} {number(javelin, k, 'javelin')!r}" for k in JAVELIN]
    lines += [f"{k} {number(aero, k, 'aero')!r}" for k in AERO]
    lines.append(f"pitch_damping_cmq {number(aero, 'pitch_damping_cmq', 'aero', 0.0)!r}")
    lines.append(f"symmetric {1 if aero.get('symmetric', False) else 0}")
    tables = aero.get("table")
    if not isinstance(tables, list) or not tables:
        raise Bad("aero.table: at least one [[aero.table]] is needed")
    lines.append(f"tables {len(tables)}")
    for i, t in enumerate(tables):
        where = f"aero.table[{i}]"
        speed = number(t, "airspeed_mps", where, 0.0 if len(tables) == 1 else None)
        points = t.get("points")
        if not isinstance(points, list) or len(points) < 2:
            raise Bad(f"{where}.points: at least two points are needed")
        lines.append(f"table {speed!r} {len(points)}")
        for j, p in enumerate(points):
            if not isinstance(p, list) or len(p) != 4:
                raise Bad(f"{where}.points[{j}]: expected [alpha_deg, cl, cd, cm]")
            values = [as_number(v, f"{where}.points[{j}]") for v in p]
            lines.append("point " + " ".join(repr(v) for v in values))
    return "\n".join(lines) + "\n"


def main(argv):
    if len(argv) != 2:
        print("usage: flatten.py MODEL.toml > MODEL.flat", file=sys.stderr)
        return 2
    path = argv[1]
    try:
        with open(path, "rb") as f:
            model = tomllib.load(f)
        text = flatten(model)
    except OSError as e:
        print(f"error: {path}: {e.strerror}", file=sys.stderr)
        return 1
    except tomllib.TOMLDecodeError as e:
        print(f"error: {path}: not TOML: {e}", file=sys.stderr)
        return 1
    except Bad as e:
        print(f"error: {path}: {e}", file=sys.stderr)
        return 1
    sys.stdout.write(f"# flattened from {path} by benches/yardstick/flatten.py\n{text}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
