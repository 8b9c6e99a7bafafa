#!/usr/bin/python3
"""Compare the per-case datasets and tables of two armsweep results files, value by value.

usage: h5compare.py A.h5 B.h5 [--skip PREFIX]...
Every dataset except the provenance (/provenance, root attributes) and those under each PREFIX
must have the same shape, type and bytes (NaN patterns included). Exit 0 if identical, 1
otherwise; prints the count.
"""
import sys
import h5py
import numpy as np

SKIP = ["/provenance"]


def datasets(f):
    out = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and not any(("/" + name).startswith(s) for s in SKIP):
            out["/" + name] = obj
    f.visititems(visit)
    return out


def main():
    args = sys.argv[1:]
    while "--skip" in args:
        i = args.index("--skip")
        SKIP.append(args[i + 1])
        del args[i:i + 2]
    a, b = h5py.File(args[0], "r"), h5py.File(args[1], "r")
    da, db = datasets(a), datasets(b)
    bad = sorted(set(da) ^ set(db))
    for k in bad:
        print("only in one file:", k)
    same = 0
    for k in sorted(set(da) & set(db)):
        x, y = da[k][()], db[k][()]
        if isinstance(x, bytes) or isinstance(y, bytes):
            ok = x == y
        else:
            x, y = np.asarray(x), np.asarray(y)
            ok = x.shape == y.shape and x.dtype == y.dtype and (
                x.dtype.kind == "O" and list(x.ravel()) == list(y.ravel())
                or x.dtype.kind != "O" and x.tobytes() == y.tobytes())
        if ok:
            same += 1
        else:
            print("differs:", k)
            bad.append(k)
    print("%d datasets identical, %d differ" % (same, len(bad)))
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
