#include "Resampling.h"

#include "Exception.h"
#include "ItkBridge.h"
#include "PointwiseMath.h"

#include <itkAffineTransform.h>
#include <itkDisplacementFieldTransform.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkNearestNeighborExtrapolateImageFunction.h>
#include <itkResampleImageFilter.h>

namespace disc
{
  namespace
  {
    using Resampler = itk::ResampleImageFilter<ItkImage, ItkImage, double>;

    Resampler::Pointer ResamplerOnGrid(const Image& ct, const Geometry& grid)
    {
      auto reference = ItkImage::New();
      SetGeometry(*reference, grid);  // geometry only, never allocated
      auto resampler = Resampler::New();
      resampler->SetInput(ToItk(ct));
      resampler->SetOutputParametersFromImage(reference);
      resampler->SetInterpolator(itk::LinearInterpolateImageFunction<ItkImage, double>::New());
      return resampler;
    }

    // visit(voxel index, its centre x, R(x + u(x))) for every voxel of u's grid, slices in parallel.
    template <typename Visit>
    void ForEachMappedPoint(const RigidTransform& rigid, const DisplacementField& u, const Visit& visit)
    {
      const Geometry& g = u.geometry;
#pragma omp parallel for schedule(static)
      for (int k = 0; k < g.size[2]; k++)
      {
        for (int j = 0; j < g.size[1]; j++)
        {
          for (int i = 0; i < g.size[0]; i++)
          {
            const size_t n = g.Index(i, j, k);
            const Vec3 x = g.IndexToPoint({{double(i), double(j), double(k)}});
            const Vec3 d = u.LpsAt(n);
            visit(n, x, rigid.Apply({{x[0] + d[0], x[1] + d[1], x[2] + d[2]}}));
          }
        }
      }
    }

    template <typename TResampler>
    Image Run(TResampler& resampler)
    {
      try
      {
        resampler.Update();
      }
      catch (const itk::ExceptionObject& e)
      {
        throw Exception(ErrorKind::Internal, "resampling the CT failed: " + OneLine(e.GetDescription()));
      }
      return FromItk(*resampler.GetOutput());
    }
  }

  Image ResampleRigid(const Image& ct, const Geometry& grid, const RigidTransform& transform)
  {
    auto affine = itk::AffineTransform<double, 3>::New();
    itk::AffineTransform<double, 3>::MatrixType matrix;
    itk::AffineTransform<double, 3>::OutputVectorType offset;
    for (unsigned r = 0; r < 3; r++)
    {
      for (unsigned c = 0; c < 3; c++)
      {
        matrix(r, c) = transform.matrix[r][c];
      }
      offset[r] = transform.translation[r];
    }
    affine->SetMatrix(matrix);
    affine->SetOffset(offset);
    auto resampler = ResamplerOnGrid(ct, grid);
    resampler->SetTransform(affine);
    resampler->SetExtrapolator(itk::NearestNeighborExtrapolateImageFunction<ItkImage, double>::New());
    return Run(*resampler);
  }

  Mask CoverageMask(const Geometry& ct, const Geometry& grid, const RigidTransform& transform)
  {
    Mask mask(grid, 0);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < grid.size[2]; k++)
    {
      for (int j = 0; j < grid.size[1]; j++)
      {
        for (int i = 0; i < grid.size[0]; i++)
        {
          const Vec3 index = ct.PointToIndex(transform.Apply(grid.IndexToPoint({{double(i), double(j), double(k)}})));
          mask.At(i, j, k) = ct.ContainsIndex(index) ? 1 : 0;
        }
      }
    }
    return mask;
  }

  Image ResampleThroughRigidAndField(const Image& ct, const RigidTransform& rigid, const DisplacementField& u,
                                     float outside)
  {
    const auto& n = ct.geometry.size;
    Image out(u.geometry);
    ForEachMappedPoint(rigid, u, [&](size_t v, const Vec3&, const Vec3& target) {
      const Vec3 c = ct.geometry.PointToIndex(target);
      out.voxels[v] = ct.geometry.ContainsIndex(c)
                        ? SampleTrilinear(ct.voxels.data(), n[0], n[1], n[2], static_cast<float>(c[0]),
                                          static_cast<float>(c[1]), static_cast<float>(c[2]))
                        : outside;
    });
    return out;
  }

  Image ResampleThroughField(const Image& ct, const DisplacementField& mapping, const Geometry& grid, float outside)
  {
    // Single-precision transform: the field is the size of three images, not six.
    using FieldTransform = itk::DisplacementFieldTransform<float, 3>;
    using FieldResampler = itk::ResampleImageFilter<ItkImage, ItkImage, double, float>;
    auto transform = FieldTransform::New();
    transform->SetDisplacementField(ToItkLps(mapping));  // interpolated linearly between its nodes
    auto reference = ItkImage::New();
    SetGeometry(*reference, grid);  // geometry only, never allocated
    auto resampler = FieldResampler::New();
    resampler->SetInput(ToItk(ct));
    resampler->SetOutputParametersFromImage(reference);
    resampler->SetInterpolator(itk::LinearInterpolateImageFunction<ItkImage, double>::New());
    resampler->SetTransform(transform);
    resampler->SetDefaultPixelValue(outside);
    return Run(*resampler);
  }

  DisplacementField ComposeRigidAfterField(const RigidTransform& rigid, const DisplacementField& u)
  {
    DisplacementField v(u.geometry);
    ForEachMappedPoint(rigid, u, [&](size_t n, const Vec3& x, const Vec3& target) {
      const Vec3 axes = u.geometry.LpsToAxes({{target[0] - x[0], target[1] - x[1], target[2] - x[2]}});
      for (int a = 0; a < 3; a++)
      {
        v.axis[a][n] = static_cast<float>(axes[a]);
      }
    });
    return v;
  }
}
