"""Read back every NPY file under the given directories with numpy, and
check it against the CSV written beside it (same columns, same rows, the
same numbers to the CSV's 10 significant digits). Exit status 1 on the first
file numpy refuses or that disagrees with its CSV; prints one line per file.

Used by tests/npy_numpy.rs (issue 24: "every NPY written read back by numpy
in a test"): python3 tests/python/npy_readback.py DIR...
"""
import csv
import math
import pathlib
import sys

import numpy as np


def check(path: pathlib.Path) -> str:
    a = np.load(path, allow_pickle=False)
    sibling = path.with_suffix(".csv")
    if not sibling.exists():
        return f"{a.dtype} {a.shape}"
    with open(sibling, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    if a.dtype.names is not None:
        names = list(a.dtype.names)
        if names != header:
            raise ValueError(f"fields {names} != CSV header {header}")
        if a.shape != (len(body),):
            raise ValueError(f"shape {a.shape} != {len(body)} CSV rows")
        for i, row in enumerate(body):
            for name, cell in zip(names, row):
                v = a[i][name]
                kind = a.dtype[name].kind
                if kind == "f":
                    want = float(cell) if cell != "" else math.nan
                    if not (math.isnan(want) and math.isnan(v)) and not math.isclose(
                        v, want, rel_tol=1e-9, abs_tol=1e-300
                    ):
                        raise ValueError(f"row {i} {name}: {v} != CSV {cell}")
                elif kind in "iu":
                    if int(v) != int(cell):
                        raise ValueError(f"row {i} {name}: {v} != CSV {cell}")
                elif kind == "b":
                    if bool(v) != (cell == "true"):
                        raise ValueError(f"row {i} {name}: {v} != CSV {cell}")
                else:
                    if str(v) != cell:
                        raise ValueError(f"row {i} {name}: {v!r} != CSV {cell!r}")
    else:
        if a.ndim != 2 or a.shape != (len(body), len(header)):
            raise ValueError(f"shape {a.shape} != CSV {len(body)} x {len(header)}")
        want = np.array([[float(c) for c in r] for r in body]).reshape(a.shape)
        if not np.allclose(a, want, rtol=1e-9, atol=0.0, equal_nan=True):
            k = np.argmax(~np.isclose(a, want, rtol=1e-9, atol=0.0))
            raise ValueError(f"value {k}: {a.flat[k]} != CSV {want.flat[k]}")
    return f"{a.dtype} {a.shape} = CSV"


def main() -> int:
    files = sorted(p for d in sys.argv[1:] for p in pathlib.Path(d).rglob("*.npy"))
    if not files:
        print("no NPY files found", file=sys.stderr)
        return 1
    for p in files:
        try:
            print(f"{p}: {check(p)}")
        except Exception as e:  # every failure is reported, with its file
            print(f"{p}: {type(e).__name__}: {e}", file=sys.stderr)
            return 1
    print(f"{len(files)} NPY files read back by numpy {np.__version__}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
