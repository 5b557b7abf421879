#include "ReviewVolumes.h"

#include "ContourRasterizer.h"
#include "Exception.h"
#include "FieldOfView.h"
#include "JacobianDeterminant.h"
#include "PointwiseMath.h"
#include "RegGrid.h"
#include "Resampling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace disc
{
  namespace
  {
    DisplayVolume ToDisplay(const Image& image)
    {
      DisplayVolume out(image.geometry);
      constexpr float lo = std::numeric_limits<int16_t>::min(), hi = std::numeric_limits<int16_t>::max();
      const long long count = static_cast<long long>(image.voxels.size());
#pragma omp parallel for schedule(static)
      for (long long n = 0; n < count; n++)
      {
        const float v = image.voxels[n];
        out.voxels[n] = static_cast<int16_t>(std::isfinite(v) ? std::lround(std::clamp(v, lo, hi)) : 0);
      }
      return out;
    }

    std::vector<StructureMask> Rasterize(const std::vector<Structure>* structures, const Geometry& grid)
    {
      std::vector<StructureMask> masks;
      if (!structures)
      {
        return masks;
      }
      const double voxelCc = grid.spacing[0] * grid.spacing[1] * grid.spacing[2] / 1000.0;
      for (const Structure& s : *structures)
      {
        StructureMask& m = masks.emplace_back();
        m.name = s.name;
        m.colour = s.color;
        const Mask full = RasterizeContours(s.contours, grid);
        const size_t count = static_cast<size_t>(std::count(full.voxels.begin(), full.voxels.end(), 1));
        m.volumeCc = count * voxelCc;
        m.empty = count == 0;
        if (!m.empty)
        {
          m.box = BoundingBox(full);
          m.mask = Crop(full, m.box);
        }
      }
      return masks;
    }

    // The REG grid node nearest each CBCT voxel decides whether that node is in the field of view.
    void FieldStatistics(ReviewVolumes& v)
    {
      const Geometry& reg = v.field.geometry;
      const Geometry& cbct = v.fieldOfView.geometry;
      double maxMm = 0, minDet = INFINITY;
      size_t nodes = 0, folded = 0;
      for (int k = 0; k < reg.size[2]; k++)
      {
        for (int j = 0; j < reg.size[1]; j++)
        {
          for (int i = 0; i < reg.size[0]; i++)
          {
            const Vec3 at = cbct.PointToIndex(reg.IndexToPoint({{double(i), double(j), double(k)}}));
            const int ci = ClampIndex(static_cast<int>(std::lround(at[0])), cbct.size[0]);
            const int cj = ClampIndex(static_cast<int>(std::lround(at[1])), cbct.size[1]);
            const int ck = ClampIndex(static_cast<int>(std::lround(at[2])), cbct.size[2]);
            if (!v.fieldOfView.At(ci, cj, ck))
            {
              continue;
            }
            const size_t n = reg.Index(i, j, k);
            const Vec3 u = v.field.LpsAt(n);
            maxMm = std::max(maxMm, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
            minDet = std::min(minDet, static_cast<double>(v.jacobian.voxels[n]));
            folded += v.jacobian.voxels[n] <= 0;
            nodes++;
          }
        }
      }
      v.maxDisplacementMm = maxMm;
      v.minJacobian = nodes ? minDet : NAN;
      v.shareFolded = nodes ? static_cast<double>(folded) / nodes : NAN;
    }

    // The continuous REG grid index of pixel (x, y) of a CBCT slice.
    Vec3 RegIndexOf(const ReviewVolumes& v, Plane plane, int index, int x, int y)
    {
      const Geometry& cbct = v.cbct.geometry;
      const std::array<int, 3> voxel = VoxelOf(cbct, plane, index, x, y);
      return v.field.geometry.PointToIndex(cbct.IndexToPoint({{double(voxel[0]), double(voxel[1]), double(voxel[2])}}));
    }

    template <typename T>
    Slice<T> EmptySlice(const SliceShape& shape, T value)
    {
      Slice<T> s;
      s.width = shape.width;
      s.height = shape.height;
      s.values.assign(static_cast<size_t>(shape.width) * shape.height, value);
      return s;
    }
  }

  Slice<uint8_t> StructureMask::SliceOf(const Geometry& grid, Plane plane, int index) const
  {
    Slice<uint8_t> s = EmptySlice<uint8_t>(ShapeOf(grid, plane), 0);
    if (empty)
    {
      return s;
    }
    for (int y = 0; y < s.height; y++)
    {
      for (int x = 0; x < s.width; x++)
      {
        const std::array<int, 3> v = VoxelOf(grid, plane, index, x, y);
        bool inside = true;
        for (int a = 0; a < 3; a++)
        {
          inside = inside && v[a] >= box.first[a] && v[a] <= box.last[a];
        }
        if (inside)
        {
          s.values[static_cast<size_t>(y) * s.width + x] =
            mask.At(v[0] - box.first[0], v[1] - box.first[1], v[2] - box.first[2]);
        }
      }
    }
    return s;
  }

  size_t ReviewVolumes::Bytes() const
  {
    size_t bytes = (ct.voxels.size() + cbct.voxels.size() + corrected.voxels.size() + rigidCt.voxels.size() +
                    deformedCt.voxels.size()) * sizeof(int16_t) + fieldOfView.voxels.size() +
                   (3 * field.axis[0].size() + jacobian.voxels.size()) * sizeof(float);
    for (const auto* list : {&ctStructures, &cbctStructures})
    {
      for (const StructureMask& m : *list)
      {
        bytes += m.mask.voxels.size();
      }
    }
    return bytes;
  }

  ReviewVolumes BuildReviewVolumes(const ReviewInputs& in)
  {
    if (!in.ct || !in.cbct || !in.correctedCbct || !in.registration)
    {
      throw Exception(ErrorKind::Internal, "the review needs the CT, the CBCT, the corrected CBCT and the REG");
    }
    const Geometry& grid = in.cbct->geometry;
    if (!in.correctedCbct->geometry.SameGridAs(grid))
    {
      throw Exception(ErrorKind::BadInput, "the corrected CBCT is not on the CBCT's grid");
    }
    ReviewVolumes v;
    v.ct = ToDisplay(*in.ct);
    v.cbct = ToDisplay(*in.cbct);
    v.corrected = ToDisplay(*in.correctedCbct);
    v.fieldOfView = EstimateCbctFieldOfView(*in.cbct, in.cbctPaddingValue);

    // The same mappings RegisterCase applied: R alone, then R(x + u(x)), u interpolated from the
    // REG's grid (which spans the CBCT's). R being affine, R(x + u(x)) - x interpolated from
    // the REG grid's nodes is the same mapping as u interpolated first, composed per CBCT voxel,
    // without two CBCT-sized fields (7 of 20 s on a 512x512x134 CBCT).
    const RigidTransform rigid = in.registration->RegisteredToSource();
    v.field = in.registration->EngineField();
    v.rigidCt = ToDisplay(ResampleRigid(*in.ct, grid, rigid));
    const float outside = *std::min_element(in.ct->voxels.begin(), in.ct->voxels.end());
    v.deformedCt = ToDisplay(ResampleThroughField(*in.ct, ComposeRigidAfterField(rigid, v.field), grid, outside));
    v.jacobian = JacobianDeterminantMap(v.field);
    FieldStatistics(v);
    v.ctStructures = Rasterize(in.ctStructures, in.ct->geometry);
    v.cbctStructures = Rasterize(in.cbctStructures, grid);
    return v;
  }

  FieldSlice SampleFieldSlice(const ReviewVolumes& v, Plane plane, int index)
  {
    const Geometry& cbct = v.cbct.geometry;
    if (index < 0 || index >= SliceCount(cbct, plane))
    {
      throw Exception(ErrorKind::BadRequest, "Slice " + std::to_string(index) + " is outside the CBCT");
    }
    const SliceShape shape = ShapeOf(cbct, plane);
    FieldSlice f{EmptySlice<float>(shape, 0), EmptySlice<float>(shape, 0), EmptySlice<float>(shape, 0)};
    for (int y = 0; y < shape.height; y++)
    {
      for (int x = 0; x < shape.width; x++)
      {
        const Vec3 lps = SampleField(v.field, RegIndexOf(v, plane, index, x, y));
        const Vec3 a = cbct.LpsToAxes(lps);  // mm along the CBCT's i, j, k
        const size_t n = static_cast<size_t>(y) * shape.width + x;
        f.magnitude.values[n] = static_cast<float>(std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]));
        switch (plane)
        {
          case Plane::Axial:
            f.dx.values[n] = static_cast<float>(a[0] / cbct.spacing[0]);
            f.dy.values[n] = static_cast<float>(a[1] / cbct.spacing[1]);
            break;
          case Plane::Coronal:  // y runs against k
            f.dx.values[n] = static_cast<float>(a[0] / cbct.spacing[0]);
            f.dy.values[n] = static_cast<float>(-a[2] / cbct.spacing[2]);
            break;
          default:
            f.dx.values[n] = static_cast<float>(a[1] / cbct.spacing[1]);
            f.dy.values[n] = static_cast<float>(-a[2] / cbct.spacing[2]);
        }
      }
    }
    return f;
  }

  Slice<float> SampleJacobianSlice(const ReviewVolumes& v, Plane plane, int index)
  {
    const Geometry& cbct = v.cbct.geometry;
    if (index < 0 || index >= SliceCount(cbct, plane))
    {
      throw Exception(ErrorKind::BadRequest, "Slice " + std::to_string(index) + " is outside the CBCT");
    }
    const Geometry& reg = v.jacobian.geometry;
    Slice<float> s = EmptySlice<float>(ShapeOf(cbct, plane), 1.0f);
    for (int y = 0; y < s.height; y++)
    {
      for (int x = 0; x < s.width; x++)
      {
        const Vec3 at = RegIndexOf(v, plane, index, x, y);
        s.values[static_cast<size_t>(y) * s.width + x] =
          SampleTrilinear(v.jacobian.voxels.data(), reg.size[0], reg.size[1], reg.size[2], static_cast<float>(at[0]),
                          static_cast<float>(at[1]), static_cast<float>(at[2]));
      }
    }
    return s;
  }
}
