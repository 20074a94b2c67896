#!/usr/bin/env python3
"""Write the floor checkerboard of scene_pregrasp.xml as two OBJ meshes.

The floor used to be a plane with a checker texture.  Mesa's software
rasteriser pays for texture sampling on every floor pixel (about 40 % of the
head camera's image): 3.3-4.6 ms of rasterisation per 656 x 492 frame with the
texture, 2.0-2.1 ms with the same squares as untextured geometry (measured with
`reemvs bench`, see README).  The picture is the same: squares of the two
colours the texture had, one draw call per colour.

Each square is its top face alone, two triangles at z = 0.  The squares were
boxes 1 mm thick (a closed mesh, for a volume), but MuJoCo 2.2.2 compiles an
open mesh of a geom of the world body as well, and the boxes' sides cost
triangles the camera hardly sees: 9 of the head camera's 322752 pixels change,
and a pregrasp frame takes 2.76-2.89 ms to rasterise against 3.10-3.16 ms
(issue 33; measured on llvmpipe with LP_NUM_THREADS=0, 40 frames).

Usage:

    tools/make_floor.py models/meshes
"""
import pathlib
import sys

HALF_EXTENT = 3.0   # m: the floor spans [-3, 3] x [-3, 3], as the plane did
SQUARES = 16        # per side: 0.375 m squares, the texture's 8 repeats of 2 x 2


def squares_obj(parity):
    side = 2 * HALF_EXTENT / SQUARES
    lines = [f"# reemvs floor: the {'light' if parity == 0 else 'dark'} squares, "
             f"written by tools/make_floor.py"]
    faces = []
    count = 0
    for i in range(SQUARES):
        for j in range(SQUARES):
            if (i + j) % 2 != parity:
                continue
            x0, y0 = -HALF_EXTENT + side * i, -HALF_EXTENT + side * j
            for cx, cy in ((0, 0), (1, 0), (1, 1), (0, 1)):
                lines.append(f"v {x0 + cx * side:.4f} {y0 + cy * side:.4f} 0.0000")
            base = count * 4 + 1
            faces += [f"f {base} {base + 1} {base + 2}", f"f {base} {base + 2} {base + 3}"]  # upward, counter-clockwise
            count += 1
    return "\n".join(lines + faces) + "\n"


def main():
    if len(sys.argv) != 2:
        print("usage: tools/make_floor.py OUTPUT_DIR   (the shipped meshes: models/meshes)", file=sys.stderr)
        return 2
    out = pathlib.Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    for parity, name in ((0, "floor_light.obj"), (1, "floor_dark.obj")):
        (out / name).write_text(squares_obj(parity))
    return 0


if __name__ == "__main__":
    sys.exit(main())
