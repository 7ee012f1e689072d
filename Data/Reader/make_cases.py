#!/usr/bin/env python3
"""Writes the small reference polygon networks of Data/Reader as ASCII .vtp files.

They stand for networks written by other programs (plain polygons, no FoamVTK arrays) and for
bad files the reader must refuse. Regenerate with:  python3 Data/Reader/make_cases.py
The expected outcome of reading each file is in expected.tsv (kept by hand).
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def vtp(points, polys, lines=None, field=""):
    pts = "\n".join(f"          {x!r} {y!r} 0" for x, y in points)
    def cellarray(cells):
        conn = " ".join(str(i) for c in cells for i in c)
        offs, o = [], 0
        for c in cells:
            o += len(c)
            offs.append(str(o))
        return conn, " ".join(offs)
    out = ['<?xml version="1.0"?>',
           '<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">',
           '  <PolyData>'] + ([field] if field else []) + [
           f'    <Piece NumberOfPoints="{len(points)}" NumberOfVerts="0" '
           f'NumberOfLines="{len(lines or [])}" NumberOfStrips="0" NumberOfPolys="{len(polys)}">',
           '      <Points>',
           '        <DataArray type="Float64" NumberOfComponents="3" format="ascii">',
           pts,
           '        </DataArray>',
           '      </Points>']
    for name, cells in (("Lines", lines or []), ("Polys", polys)):
        conn, offs = cellarray(cells)
        out += [f'      <{name}>',
                f'        <DataArray type="Int64" Name="connectivity" format="ascii">{conn}</DataArray>',
                f'        <DataArray type="Int64" Name="offsets" format="ascii">{offs}</DataArray>',
                f'      </{name}>']
    out += ['    </Piece>', '  </PolyData>', '</VTKFile>', '']
    return "\n".join(out)


def hexagon_patch(shared=True, flip=()):
    """Seven regular pointy-top hexagons of side 1: a centre and its ring."""
    w = math.sqrt(3.0)
    centres = [(0.0, 0.0)] + [(w * math.cos(math.pi / 3 * k), w * math.sin(math.pi / 3 * k))
                              for k in range(6)]
    points, index, polys = [], {}, []
    for c, (cx, cy) in enumerate(centres):
        poly = []
        for k in range(6):
            a = math.pi / 6 + k * math.pi / 3
            p = (round(cx + math.cos(a), 12) + 0.0, round(cy + math.sin(a), 12) + 0.0)
            if shared and p in index:
                poly.append(index[p])
            else:
                index[p] = len(points)
                points.append(p)
                poly.append(index[p])
        polys.append(poly[::-1] if c in flip else poly)
    return points, polys


def write(name, text):
    with open(os.path.join(HERE, name), "w") as f:
        f.write(text)


def main():
    pts, polys = hexagon_patch(shared=True, flip=(2, 5))
    write("plain-hexagons.vtp", vtp(pts, polys))
    pts, polys = hexagon_patch(shared=False)
    write("plain-tiles.vtp", vtp(pts, polys))
    # 2 x 2 unit squares: the centre joins four edges.
    sq = [(float(i), float(j)) for j in range(3) for i in range(3)]
    idx = lambda i, j: j * 3 + i
    polys = [[idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)]
             for j in range(2) for i in range(2)]
    write("bad-squares.vtp", vtp(sq, polys))
    # The same hexagon twice.
    pts, polys = hexagon_patch()
    write("bad-overlap.vtp", vtp(pts, polys + [polys[3]]))
    # Two separate squares: each cell meets no other.
    pts = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (3.0, 0.0), (4.0, 0.0), (4.0, 1.0),
           (3.0, 1.0)]
    write("bad-islands.vtp", vtp(pts, [[0, 1, 2, 3], [4, 5, 6, 7]]))
    # Lines only.
    write("bad-lines.vtp", vtp([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], [], lines=[[0, 1, 2]]))
    # Not XML at all, and an XML file cut short.
    write("bad-notxml.vtp", "this is not a VTK file\n")
    text = vtp(*hexagon_patch())
    write("bad-truncated.vtp", text[: len(text) // 2])
    # Claims to be one of our files but carries only the version array.
    pts, polys = hexagon_patch()
    field = ('    <FieldData>\n'
             '      <DataArray type="Int32" Name="FoamFormatVersion" NumberOfTuples="1" '
             'format="ascii">1</DataArray>\n'
             '    </FieldData>')
    write("bad-foam-arrays.vtp", vtp(pts, polys, field=field))


if __name__ == "__main__":
    main()
