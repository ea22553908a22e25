"""Readers for every file the engine writes, plain or gzip-compressed (docs/python.md).

Pure Python (the standard library and NumPy): they work from the source tree without the
compiled module, so the project's scripts use them as they are (scripts/, workflow/scripts/).

    series_path(path)      path, or path + ".gz" when only that exists; None if neither does
    open_text(path)        a text stream of a file or of its compressed copy
    read_rows(path)        an engine CSV as a list of {column: text} rows (the '#' line left out)
    read_rows_growing(path)  the same for a file a running sweep is still writing: (rows, cut),
                           a gzip stream that ends mid-way read to its last complete row
    read_csv(path)         an engine CSV as {column: NumPy array}
    read_state(path)       a state file (final_state.json, relaxed_state.json, .json.gz) as a dict
    read_snapshot(path)    a snapshot (.vtp or .vtp.gz) as a Snapshot: points, polygons (the
                           bubbles), lines (the walls), point and cell arrays
"""
import csv
import gzip
import json
import os
import xml.etree.ElementTree as ET

import numpy as np

__all__ = ["series_path", "open_text", "read_rows", "read_rows_growing", "read_csv", "read_state", "read_snapshot", "Snapshot"]


def series_path(path):
    """`path` if it exists, else its compressed copy `path + ".gz"`; None if neither does."""
    path = os.fspath(path)
    if os.path.exists(path):
        return path
    if not path.endswith(".gz") and os.path.exists(path + ".gz"):
        return path + ".gz"
    return None


def open_text(path):
    """A text stream of an engine output file (a CSV file, a state, a snapshot) or of its
    compressed copy (a finished study keeps its states and snapshots gzipped)."""
    found = series_path(path)
    if found is None:
        raise FileNotFoundError(f"{path}: no such file (nor {path}.gz)")
    return gzip.open(found, "rt") if found.endswith(".gz") else open(found)


def read_rows(path):
    """The rows of one of the engine's CSV files as dicts of text, the comment line left out."""
    with open_text(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def read_rows_growing(path):
    """(rows, cut): read_rows() for a series that a running sweep may still be writing. Its gzip
    stream can end before its end-of-stream marker; the lines decoded up to there are kept, the
    last one only if complete, and `cut` says it happened. A whole file gives read_rows()'s rows
    and cut False."""
    lines, cut = [], False
    with open_text(path) as f:
        try:
            for line in f:
                lines.append(line)
        except EOFError:
            cut = True
    if lines and not lines[-1].endswith("\n"):
        lines.pop()
    return list(csv.DictReader(line for line in lines if not line.startswith("#"))), cut


def read_csv(path):
    """One of the engine's CSV files as a dict of NumPy arrays, one per column (an empty cell,
    as the velocity profile's empty bins, reads as NaN)."""
    with open_text(path) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    head, body = rows[0], rows[1:]
    return {h: np.array([float(r[k]) if r[k] != "" else np.nan for r in body]) for k, h in enumerate(head)}


def read_state(path):
    """A state file as the engine wrote it (dysmal-state-1: bubbles with their nodes, walls,
    time), plain or compressed."""
    with open_text(path) as f:
        return json.load(f)


class Snapshot:
    """One snapshot of the `snapshots` observable (VTK PolyData, ascii): `points` (N x 2, m;
    the nodes, then two points per wall), `polygons` (one array of point indices per bubble, in
    bubble order), `lines` (the walls'), `point` ({name: array}, e.g. point["velocity"] N x 3)
    and `cell` ({name: array} in VTK's cell order: the walls' lines first, then the bubbles);
    bubble(name) is a cell array's values for the bubbles alone."""

    def __init__(self, points, polygons, lines, point, cell):
        self.points, self.polygons, self.lines, self.point, self.cell = points, polygons, lines, point, cell

    def bubble(self, name):
        return self.cell[name][len(self.lines):]


def _values(array):
    comps = int(array.get("NumberOfComponents", "1"))
    kind = int if array.get("type", "").startswith(("Int", "UInt")) else float
    v = np.array([kind(x) for x in (array.text or "").split()])
    return v.reshape(-1, comps) if comps > 1 else v


def read_snapshot(path):
    """A snapshot (.vtp, or .vtp.gz as a finished study keeps it) as a Snapshot."""
    with open_text(path) as f:
        root = ET.parse(f).getroot()
    piece = root.find("PolyData/Piece")
    if piece is None or piece.find("Points/DataArray") is None:
        raise ValueError(f"{path}: not a VTK PolyData snapshot")
    if any(a.get("format") != "ascii" for a in piece.iter("DataArray")):
        raise ValueError(f"{path}: only the engine's ascii snapshots are read here")
    points = _values(piece.find("Points/DataArray"))[:, :2]

    def cells(tag):
        e = piece.find(tag)
        if e is None:
            return []
        arrays = {a.get("Name"): _values(a) for a in e.findall("DataArray")}
        out, start = [], 0
        for end in arrays["offsets"]:
            out.append(arrays["connectivity"][start:end])
            start = int(end)
        return out

    point = {a.get("Name"): _values(a) for a in piece.findall("PointData/DataArray")}
    cell = {a.get("Name"): _values(a) for a in piece.findall("CellData/DataArray")}
    return Snapshot(points, cells("Polys"), cells("Lines"), point, cell)
