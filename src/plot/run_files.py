"""Reading a run's, comparison's or sweep's files for the figures and the page.

A damaged file (a log cut mid-row, a summary that is not JSON) raises BadRunFile naming the
file, the line and what is wrong; `guarded` turns it into the command line's message and exit
code 1, as `formation render` reports the same files, never a traceback.
"""

import csv
import json
import math
import os
import sys

# The PNG text chunk in which plot_run.py says where a figure's time axis is (report.py reads it).
TIME_AXIS_KEY = "formation:time-axis"

EXIT_BAD_INPUT = 1
EXIT_WRITE_FAILED = 4


class BadRunFile(Exception):
    """A file of the directory that cannot be read as the project writes it."""


def read_json(path):
    try:
        with open(path, encoding="utf-8") as handle:
            return json.load(handle)
    except json.JSONDecodeError as error:
        raise BadRunFile(f"{path}:{error.lineno}:{error.colno}: not valid JSON ({error.msg}); "
                         "the file is damaged or was cut short") from None
    except (OSError, UnicodeDecodeError) as error:
        raise BadRunFile(f"{path}: cannot be read: {error}") from None


def read_csv(path):
    """The rows of a CSV log as dicts, each checked to be whole: as many fields as the header,
    and the file ending in a newline (else its last row was cut)."""
    try:
        with open(path, newline="", encoding="utf-8") as handle:
            text = handle.read()
    except (OSError, UnicodeDecodeError) as error:
        raise BadRunFile(f"{path}: cannot be read: {error}") from None
    if not text:
        raise BadRunFile(f"{path}: is empty (no header)")
    lines = text.splitlines()
    if not text.endswith("\n"):
        raise BadRunFile(f"{path}:{len(lines)}: the last row is cut short (no newline at its "
                         "end)")
    reader = csv.reader(lines)
    header = next(reader)
    rows = []
    for number, fields in enumerate(reader, start=2):
        if len(fields) != len(header):
            raise BadRunFile(f"{path}:{number}: expected {len(header)} columns, found "
                             f"{len(fields)}")
        rows.append(dict(zip(header, fields)))
    return rows


def further_backends(out_dir):
    """The backends of a comparison directory after its first two: those with a
    comparison_<backend>.json, in name order."""
    return sorted(name[len("comparison_"):-len(".json")] for name in os.listdir(out_dir)
                  if name.startswith("comparison_") and name.endswith(".json"))


def comparison_backends(out_dir):
    """A comparison directory's backends, the reference first and the second next (its
    comparison.json), then the further ones; [] for a run directory."""
    path = os.path.join(out_dir, "comparison.json")
    if not os.path.exists(path):
        return []
    comparison = read_json(path)
    backends = [comparison["first"], comparison["second"]]
    backends += further_backends(out_dir)
    return backends if all(os.path.exists(os.path.join(out_dir, b, "trajectory.csv"))
                           for b in backends) else []


def check_log_end(path):
    """Checks, without reading all of it, that a CSV log ends on a whole row: a newline at its
    end and as many fields in its last row as in its header (what a cut leaves wrong)."""
    try:
        with open(path, "rb") as handle:
            header = handle.readline()
            handle.seek(0, 2)
            size = handle.tell()
            handle.seek(max(0, size - 65536))
            tail = handle.read()
    except OSError as error:
        raise BadRunFile(f"{path}: cannot be read: {error}") from None
    if not header.endswith(b"\n"):
        raise BadRunFile(f"{path}:1: the header is cut short (no newline at its end)")
    if not tail.endswith(b"\n"):
        raise BadRunFile(f"{path}: the last row is cut short (no newline at its end)")
    last = tail[:-1].rsplit(b"\n", 1)[-1]
    if last != header[:-1] and last.count(b",") != header.count(b","):
        raise BadRunFile(f"{path}: the last row has {last.count(b',') + 1} fields, the header "
                         f"{header.count(b',') + 1}")


def number(path, row_number, key, text):
    """A numeric field; "" is NaN (a column with no value at that sample)."""
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise BadRunFile(f"{path}:{row_number}: {key} = {text!r} is not a number") from None


def guarded(main, *arguments):
    """Runs main(*arguments); a BadRunFile ends the process with its message and exit code 1,
    a failure to write an output with exit code 4."""
    try:
        main(*arguments)
    except BadRunFile as error:
        print(f"formation: error: {error}", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)
    except OSError as error:
        print(f"formation: error: {error}", file=sys.stderr)
        sys.exit(EXIT_WRITE_FAILED)
