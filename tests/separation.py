"""Separation measures of a two-phase frame: centroid heights and the share of the light
phase's volume above the heavy phase's centroid (used by docs and by hand)."""
import sys
from read_ply import read_ply


def separation(path, light=0, heavy=1, up=1):
    names, rows = read_ply(path)
    al, ah = names.index(f"alpha_{light}"), names.index(f"alpha_{heavy}")
    vl = sum(r[al] for r in rows)
    vh = sum(r[ah] for r in rows)
    yl = sum(r[al] * r[up] for r in rows) / vl
    yh = sum(r[ah] * r[up] for r in rows) / vh
    above = sum(r[al] for r in rows if r[up] > yh) / vl
    return yl, yh, above


if __name__ == "__main__":
    for p in sys.argv[1:]:
        yl, yh, above = separation(p)
        print(f"{p}: light centroid {yl:.4f} heavy {yh:.4f} dy {yl - yh:.4f}  light above heavy centroid {above:.3f}")
