#!/usr/bin/python3
"""An independent reader of a DICOM Deformable Spatial Registration, for the tests.

Written from PS3.3 (A.39.2, C.20.3), not from DISC's writer: a point p of the Registered RCS
(the REG's own Frame of Reference) addresses, in the Source RCS of an item of the Deformable
Registration Sequence, the point given by equation C.20.3-1,

    source = M_post . (M_pre . p + D(p))

where M_pre / M_post are the 4x4 Frame of Reference Transformation Matrices of the Pre / Post
Deformation Matrix Registration Sequences (identity when absent) and D the Vector Grid Data. The
grid node (i, j, k) lies at  IPP + i rx ROW + j ry COL + k rz (ROW x COL)  (Image Position and
Orientation (Patient), Grid Resolution), vectors are stored row by row, plane by plane
(C.20.3.1.3). Between nodes the standard leaves interpolation to the reader (C.20.3.1.2):
trilinear here, clamped to the grid.

Usage: reg_reader.py map REG_FILE POINTS_JSON
  POINTS_JSON holds {"CbctPoints": [[x, y, z], ...]} (Registered RCS, mm). Prints one JSON object:
  {"RegisteredFrame", "Items": [{"SourceFrame", "Images", "HasGrid"}], "GridDimensions",
   "SourcePoints": [[x, y, z], ...]} mapped through the item that carries the grid.
Needs pydicom and numpy (Debian: python3-pydicom, python3-numpy).
"""

import json
import sys

import numpy
import pydicom


def matrix(item, keyword):
    """The 4x4 matrix of a Pre/Post Deformation Matrix Registration Sequence, identity if absent."""
    if keyword not in item or len(item[keyword].value) == 0:
        return numpy.identity(4)
    values = [float(v) for v in item[keyword].value[0].FrameOfReferenceTransformationMatrix]
    return numpy.array(values).reshape(4, 4)


class Grid:
    def __init__(self, grid):
        orientation = numpy.array([float(v) for v in grid.ImageOrientationPatient])
        self.row = orientation[:3]
        self.column = orientation[3:]
        self.depth = numpy.cross(self.row, self.column)
        self.start = numpy.array([float(v) for v in grid.ImagePositionPatient])
        self.resolution = numpy.array([float(v) for v in grid.GridResolution])
        self.dimensions = [int(v) for v in grid.GridDimensions]
        nx, ny, nz = self.dimensions
        data = numpy.frombuffer(grid.VectorGridData, dtype="<f4")
        if data.size != 3 * nx * ny * nz:
            raise ValueError("Vector Grid Data holds %d values, Grid Dimensions ask %d" % (data.size, 3 * nx * ny * nz))
        self.vectors = data.reshape(nz, ny, nx, 3)

    def offset(self, point):
        """D at a Registered RCS point: trilinear between the nodes around it."""
        relative = numpy.asarray(point, dtype=float) - self.start
        index = numpy.array([relative.dot(self.row), relative.dot(self.column), relative.dot(self.depth)]) / self.resolution
        upper = numpy.array(self.dimensions) - 1
        index = numpy.clip(index, 0, upper)
        low = numpy.minimum(numpy.floor(index).astype(int), numpy.maximum(upper - 1, 0))
        fraction = index - low
        result = numpy.zeros(3)
        for dz in (0, 1):
            for dy in (0, 1):
                for dx in (0, 1):
                    i, j, k = (min(low[0] + dx, upper[0]), min(low[1] + dy, upper[1]), min(low[2] + dz, upper[2]))
                    weight = ((fraction[0] if dx else 1 - fraction[0]) * (fraction[1] if dy else 1 - fraction[1])
                              * (fraction[2] if dz else 1 - fraction[2]))
                    result += weight * self.vectors[k, j, i]
        return result


def read(path):
    dataset = pydicom.dcmread(path)
    if dataset.SOPClassUID != "1.2.840.10008.5.1.4.1.1.66.3":
        raise ValueError("not a Deformable Spatial Registration: " + dataset.SOPClassUID)
    items = []
    deformable = None
    for item in dataset.DeformableRegistrationSequence:
        has_grid = "DeformableRegistrationGridSequence" in item and len(item.DeformableRegistrationGridSequence) > 0
        images = len(item.ReferencedImageSequence) if "ReferencedImageSequence" in item else 0
        items.append({"SourceFrame": item.SourceFrameOfReferenceUID, "Images": images, "HasGrid": has_grid})
        if has_grid and deformable is None:
            deformable = item
    if deformable is None:
        raise ValueError("no item carries a Deformable Registration Grid")
    return dataset, items, deformable


def map_points(path, points):
    dataset, items, item = read(path)
    pre = matrix(item, "PreDeformationMatrixRegistrationSequence")
    post = matrix(item, "PostDeformationMatrixRegistrationSequence")
    grid = Grid(item.DeformableRegistrationGridSequence[0])
    mapped = []
    for p in points:
        moved = pre.dot(numpy.append(numpy.asarray(p, dtype=float), 1.0))[:3] + grid.offset(p)
        mapped.append(list(post.dot(numpy.append(moved, 1.0))[:3]))
    return {"RegisteredFrame": dataset.FrameOfReferenceUID, "Items": items,
            "GridDimensions": grid.dimensions, "GridResolution": list(grid.resolution), "SourcePoints": mapped}


def main():
    if len(sys.argv) != 4 or sys.argv[1] != "map":
        print(__doc__)
        return 2
    with open(sys.argv[3]) as f:
        points = json.load(f)["CbctPoints"]
    print(json.dumps(map_points(sys.argv[2], points)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
