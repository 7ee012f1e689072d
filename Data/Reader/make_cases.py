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


def write_bytes(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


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

    # The inputs that crashed or hung VTK 9.1's reader (issue 14), now refused before VTK parses
    # them (Foam/VTK/FoamXMLCheck.h): declared counts that no file can hold, missing or unknown
    # types; and ids outside the points, which crashed `foam analyze`.
    pts, polys = hexagon_patch()
    good = vtp(pts, polys)
    write("crash-strips-negative.vtp", good.replace('NumberOfStrips="0"', 'NumberOfStrips="-1"'))
    field = ('    <FieldData>\n'
             '      <DataArray type="Int32" Name="Extra" NumberOfTuples="-1" '
             'format="ascii">1</DataArray>\n'
             '    </FieldData>')
    write("crash-tuples-negative.vtp", vtp(pts, polys, field=field))
    write("crash-polys-huge.vtp", good.replace('NumberOfPolys="7"',
                                               'NumberOfPolys="4611686018427387904"'))
    write("crash-components-huge.vtp", good.replace('NumberOfComponents="3"',
                                                    'NumberOfComponents="2147483648"'))
    write("crash-array-no-type.vtp", good.replace('<DataArray type="Float64" ', '<DataArray ', 1))
    write("crash-array-unknown-type.vtp",
          good.replace('<DataArray type="Float64" ', '<DataArray type="Double" ', 1))
    write("crash-file-no-type.vtp", good.replace('<VTKFile type="PolyData" ', '<VTKFile '))
    bad = [list(c) for c in polys]
    bad[0][0] = len(pts) + 5
    write("crash-point-id.vtp", vtp(pts, bad))
    bad = [list(c) for c in polys]
    bad[3][2] = -1
    write("bad-point-id-negative.vtp", vtp(pts, bad))
    write("bad-offsets.vtp", good.replace('>6 12 18 ', '>6 18 12 '))
    bad_pts = list(pts)
    bad_pts[4] = (float("nan"), bad_pts[4][1])
    write("bad-nan.vtp", vtp(bad_pts, polys))
    bad_pts[4] = (float("inf"), bad_pts[4][1])
    write("bad-inf.vtp", vtp(bad_pts, polys))
    # Our own binary format (appended raw, zlib, UInt64 headers), edited: a negative count of a
    # compressed array, the header type changed, the appended data cut short.
    ours = open(os.path.join(HERE, "..", "Analysis", "honeycomb.vtp"), "rb").read()
    write_bytes("crash-compressed-tuples-negative.vtp",
                ours.replace(b'NumberOfTuples="1"', b'NumberOfTuples="-1"', 1))
    write_bytes("crash-header-type.vtp",
                ours.replace(b'header_type="UInt64"', b'header_type="UInt32"'))
    write_bytes("bad-appended-truncated.vtp", ours[: len(ours) - 3000])


if __name__ == "__main__":
    main()
