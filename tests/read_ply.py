"""Reads the binary little-endian PLY frames mixsph writes (no dependencies beyond Python)."""
import struct
import sys


def read_ply(path):
    """Returns (names, rows): property names and a list of tuples, one per vertex."""
    with open(path, "rb") as f:
        if f.readline().strip() != b"ply":
            raise ValueError(f"{path}: not a PLY file")
        names, types, count = [], [], 0
        codes = {"float": "f", "uint": "I", "int": "i", "double": "d", "uchar": "B"}
        while True:
            line = f.readline().decode().strip()
            if line == "end_header":
                break
            parts = line.split()
            if parts[0] == "format" and parts[1] != "binary_little_endian":
                raise ValueError(f"{path}: unsupported format {parts[1]}")
            if parts[0] == "element" and parts[1] == "vertex":
                count = int(parts[2])
            if parts[0] == "property":
                types.append(codes[parts[1]])
                names.append(parts[2])
        fmt = "<" + "".join(types)
        size = struct.calcsize(fmt)
        data = f.read(size * count)
        rows = [struct.unpack_from(fmt, data, i * size) for i in range(count)]
    return names, rows


if __name__ == "__main__":
    names, rows = read_ply(sys.argv[1])
    print(len(rows), "vertices:", " ".join(names))
    for c, n in enumerate(names):
        col = [r[c] for r in rows]
        print(f"{n:>10}: min {min(col):.6g} max {max(col):.6g} mean {sum(col) / len(col):.6g}")
