#include "LabelWarp.h"

#include "Exception.h"
#include "backends/cpu/CpuParallel.h"

#include <itkImage.h>
#include <itkSignedMaurerDistanceMapImageFilter.h>

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

namespace disc
{
  namespace
  {
    // Margin (voxels) kept around the label when its distance map is computed: trilinear samples
    // near the surface then never reach the crop's edge.
    const int kMargin = 3;

    struct Crop
    {
      std::array<int, 3> start{};
      std::array<int, 3> size{};
      std::vector<float> distance;  // signed distance in mm, negative inside, x fastest

      float At(int i, int j, int k) const
      {
        return distance[(static_cast<size_t>(k) * size[1] + j) * size[0] + i];
      }
    };

    bool LabelBounds(const Mask& label, std::array<int, 3>& low, std::array<int, 3>& high)
    {
      const Geometry& g = label.geometry;
      low = g.size;
      high = {{-1, -1, -1}};
      for (int k = 0; k < g.size[2]; k++)
      {
        for (int j = 0; j < g.size[1]; j++)
        {
          for (int i = 0; i < g.size[0]; i++)
          {
            if (label.At(i, j, k) != 0)
            {
              low = {{std::min(low[0], i), std::min(low[1], j), std::min(low[2], k)}};
              high = {{std::max(high[0], i), std::max(high[1], j), std::max(high[2], k)}};
            }
          }
        }
      }
      return high[0] >= 0;
    }

    // The signed distance on the CT index box [first, last]. The box may run past the CT grid
    // (those voxels are background, as beyond the grid) or cut through the structure: the image
    // border is no boundary to ITK's distance map, so the sign inside stays right.
    Crop SignedDistance(const Mask& label, const std::array<int, 3>& first, const std::array<int, 3>& last)
    {
      using LabelImage = itk::Image<uint8_t, 3>;
      using DistanceImage = itk::Image<float, 3>;
      Crop crop;
      for (int a = 0; a < 3; a++)
      {
        crop.start[a] = first[a];
        crop.size[a] = last[a] - first[a] + 1;
      }
      const Geometry& g = label.geometry;
      auto image = LabelImage::New();
      LabelImage::RegionType region;
      region.SetSize({{static_cast<itk::SizeValueType>(crop.size[0]), static_cast<itk::SizeValueType>(crop.size[1]),
                       static_cast<itk::SizeValueType>(crop.size[2])}});
      image->SetRegions(region);
      image->SetSpacing(g.spacing.data());
      image->Allocate(true);
      for (int k = std::max(0, crop.start[2]); k < std::min(g.size[2], crop.start[2] + crop.size[2]); k++)
      {
        for (int j = std::max(0, crop.start[1]); j < std::min(g.size[1], crop.start[1] + crop.size[1]); j++)
        {
          for (int i = std::max(0, crop.start[0]); i < std::min(g.size[0], crop.start[0] + crop.size[0]); i++)
          {
            if (label.At(i, j, k) != 0)
            {
              image->SetPixel({{i - crop.start[0], j - crop.start[1], k - crop.start[2]}}, 1);
            }
          }
        }
      }
      // ITK's map is 0 on the object's boundary voxels, so its zero level is half a voxel inside
      // the object. The mean of the map of the label and minus the map of its complement is -s/2
      // on the inner boundary voxels and +s/2 on the outer ones: its zero level lies half-way.
      auto distanceOf = [&](uint8_t background) {
        using Filter = itk::SignedMaurerDistanceMapImageFilter<LabelImage, DistanceImage>;
        auto filter = Filter::New();
        filter->SetInput(image);
        filter->SetBackgroundValue(background);
        filter->SetInsideIsPositive(false);
        filter->SetSquaredDistance(false);
        filter->SetUseImageSpacing(true);
        filter->Update();
        return DistanceImage::Pointer(filter->GetOutput());
      };
      {
        const DistanceImage::Pointer object = distanceOf(0);
        crop.distance.assign(object->GetBufferPointer(), object->GetBufferPointer() + region.GetNumberOfPixels());
      }
      const DistanceImage::Pointer complement = distanceOf(1);
      const float* other = complement->GetBufferPointer();
      for (size_t v = 0; v < crop.distance.size(); v++)
      {
        crop.distance[v] = 0.5f * (crop.distance[v] - other[v]);
      }
      return crop;
    }

    // Trilinear signed distance at continuous CT index `p`; outside the crop counts as outside.
    bool InsideByDistance(const Crop& crop, const Vec3& p)
    {
      double local[3];
      int base[3];
      for (int a = 0; a < 3; a++)
      {
        local[a] = p[a] - crop.start[a];
        if (!(local[a] >= 0) || local[a] > crop.size[a] - 1)
        {
          return false;
        }
        base[a] = std::min(static_cast<int>(local[a]), crop.size[a] - 2);
        local[a] -= base[a];
      }
      double value = 0;
      for (int corner = 0; corner < 8; corner++)
      {
        const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
        const double weight = (di ? local[0] : 1 - local[0]) * (dj ? local[1] : 1 - local[1]) *
                              (dk ? local[2] : 1 - local[2]);
        if (weight != 0)
        {
          value += weight * crop.At(base[0] + di, base[1] + dj, base[2] + dk);
        }
      }
      return value < 0;
    }

    bool InsideByNearest(const Mask& label, const Vec3& p)
    {
      const Geometry& g = label.geometry;
      int index[3];
      for (int a = 0; a < 3; a++)
      {
        index[a] = static_cast<int>(std::lround(p[a]));
        if (index[a] < 0 || index[a] >= g.size[a])
        {
          return false;
        }
      }
      return label.At(index[0], index[1], index[2]) != 0;
    }

    double LongestDisplacement(const DisplacementField& field)
    {
      double longest = 0;
      for (size_t p = 0; p < field.geometry.VoxelCount(); p++)
      {
        const double x = field.axis[0][p], y = field.axis[1][p], z = field.axis[2][p];
        longest = std::max(longest, x * x + y * y + z * z);
      }
      return std::sqrt(longest);
    }

    Vec3 Affine(const Mat3& m, const Vec3& t, const Vec3& p)
    {
      Vec3 out{};
      for (int r = 0; r < 3; r++)
      {
        out[r] = m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + t[r];
      }
      return out;
    }

    // The index box of `to` that holds the index box [first, last] of `from` once mapped by
    // p -> m p + t and widened by `reach` mm, clamped to [low, high].
    bool MapBox(const Geometry& from, const std::array<int, 3>& first, const std::array<int, 3>& last, const Mat3& m,
                const Vec3& t, double reach, const Geometry& to, const std::array<int, 3>& low,
                const std::array<int, 3>& high, std::array<int, 3>& mappedFirst, std::array<int, 3>& mappedLast)
    {
      Vec3 lowIndex{{1e300, 1e300, 1e300}}, highIndex{{-1e300, -1e300, -1e300}};
      for (int corner = 0; corner < 8; corner++)
      {
        const Vec3 index{{static_cast<double>((corner & 1) ? last[0] : first[0]),
                          static_cast<double>((corner & 2) ? last[1] : first[1]),
                          static_cast<double>((corner & 4) ? last[2] : first[2])}};
        const Vec3 mapped = to.PointToIndex(Affine(m, t, from.IndexToPoint(index)));
        for (int a = 0; a < 3; a++)
        {
          lowIndex[a] = std::min(lowIndex[a], mapped[a]);
          highIndex[a] = std::max(highIndex[a], mapped[a]);
        }
      }
      for (int a = 0; a < 3; a++)
      {
        const double widen = reach / to.spacing[a] + 1;
        mappedFirst[a] = std::max(low[a], static_cast<int>(std::floor(lowIndex[a] - widen)));
        mappedLast[a] = std::min(high[a], static_cast<int>(std::ceil(highIndex[a] + widen)));
        if (mappedFirst[a] > mappedLast[a])
        {
          return false;
        }
      }
      return true;
    }

    template <typename Body>
    void ForEachSlice(int firstSlice, int lastSlice, const Body& body)
    {
      const int slices = lastSlice - firstSlice + 1;
      const int threads = std::max(1, std::min(slices, HardwareThreads()));
      std::vector<std::thread> workers;
      for (int t = 0; t < threads; t++)
      {
        workers.emplace_back([&, t]() {
          for (int k = firstSlice + t; k <= lastSlice; k += threads)
          {
            body(k);
          }
        });
      }
      for (auto& worker : workers)
      {
        worker.join();
      }
    }
  }

  Mask WarpLabel(const Mask& ctLabel, const DisplacementField& field, const RigidTransform& cbctToCt,
                 LabelWarpMethod method)
  {
    const Geometry& grid = field.geometry;
    if (ctLabel.voxels.size() != ctLabel.geometry.VoxelCount())
    {
      throw Exception(ErrorKind::BadInput, "the CT label map has fewer voxels than its geometry");
    }
    for (const auto& component : field.axis)
    {
      if (component.size() != grid.VoxelCount())
      {
        throw Exception(ErrorKind::BadInput, "the displacement field has fewer vectors than its grid");
      }
    }
    Mask warped(grid, 0);
    std::array<int, 3> low{}, high{};
    if (!LabelBounds(ctLabel, low, high))
    {
      return warped;
    }
    // Only two boxes matter: the CT voxels the CBCT grid can reach (R of the grid, widened by the
    // longest displacement) around the structure, and the CBCT voxels that can reach those.
    const double longest = LongestDisplacement(field);
    const Geometry& ct = ctLabel.geometry;
    const std::array<int, 3> gridFirst{{0, 0, 0}};
    const std::array<int, 3> gridLast{{grid.size[0] - 1, grid.size[1] - 1, grid.size[2] - 1}};
    const std::array<int, 3> around{{low[0] - kMargin, low[1] - kMargin, low[2] - kMargin}};
    const std::array<int, 3> aroundLast{{high[0] + kMargin, high[1] + kMargin, high[2] + kMargin}};
    std::array<int, 3> ctFirst{}, ctLast{}, first{}, last{};
    if (!MapBox(grid, gridFirst, gridLast, cbctToCt.matrix, cbctToCt.translation, longest, ct, around, aroundLast,
                ctFirst, ctLast))
    {
      return warped;
    }
    const std::optional<Mat3> inverted = Inverse(cbctToCt.matrix);
    if (!inverted)
    {
      throw Exception(ErrorKind::BadInput, "the CBCT to CT transform is singular");
    }
    const Mat3& inverse = *inverted;
    const Vec3 back = Affine(inverse, {{0, 0, 0}}, cbctToCt.translation);
    if (!MapBox(ct, ctFirst, ctLast, inverse, {{-back[0], -back[1], -back[2]}}, longest, grid, gridFirst, gridLast,
                first, last))
    {
      return warped;
    }
    Crop crop;
    if (method == LabelWarpMethod::SignedDistance)
    {
      crop = SignedDistance(ctLabel, ctFirst, ctLast);
    }
    const Mat3& m = cbctToCt.matrix;
    const Vec3& t = cbctToCt.translation;
    ForEachSlice(first[2], last[2], [&](int k) {
      for (int j = first[1]; j <= last[1]; j++)
      {
        for (int i = first[0]; i <= last[0]; i++)
        {
          const size_t index = grid.Index(i, j, k);
          const Vec3 x = grid.IndexToPoint({{static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)}});
          const Vec3 u = field.LpsAt(index);
          const Vec3 p = ct.PointToIndex(Affine(m, t, {{x[0] + u[0], x[1] + u[1], x[2] + u[2]}}));
          const bool inside = method == LabelWarpMethod::SignedDistance ? InsideByDistance(crop, p)
                                                                        : InsideByNearest(ctLabel, p);
          warped.voxels[index] = inside ? 1 : 0;
        }
      }
    });
    return warped;
  }
}
