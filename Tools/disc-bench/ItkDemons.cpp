// ITK's SymmetricForcesDemonsRegistrationFilter (Thirion's demons with symmetric forces, ITK's
// reference implementation) in ITK's multi-resolution framework, as the comparison the method's
// paper makes. Built only with ITK (the GPU machine has none).
#include "BenchRuns.h"

#include "Registration.h"
#include "backends/cpu/CpuBackend.h"

#include <itkImage.h>
#include <itkImportImageFilter.h>
#include <itkMultiResolutionPDEDeformableRegistration.h>
#include <itkSymmetricForcesDemonsRegistrationFilter.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace disc
{
  namespace bench
  {
    namespace
    {
      using ItkImage = itk::Image<float, 3>;
      using ItkField = itk::Image<itk::Vector<float, 3>, 3>;

      // `shift` (HU) is added to every voxel.
      ItkImage::Pointer ToItk(const Image& image, float shift)
      {
        auto out = ItkImage::New();
        ItkImage::RegionType region;
        ItkImage::SpacingType spacing;
        ItkImage::PointType origin;
        for (int a = 0; a < 3; a++)
        {
          region.SetSize(a, image.geometry.size[a]);
          spacing[a] = image.geometry.spacing[a];
          origin[a] = image.geometry.origin[a];
        }
        out->SetRegions(region);
        out->SetSpacing(spacing);
        out->SetOrigin(origin);
        ItkImage::DirectionType direction;
        for (int r = 0; r < 3; r++)
        {
          for (int c = 0; c < 3; c++)
          {
            direction(r, c) = image.geometry.direction[r][c];
          }
        }
        out->SetDirection(direction);
        out->Allocate();
        std::transform(image.voxels.begin(), image.voxels.end(), out->GetBufferPointer(),
                       [shift](float v) { return v + shift; });
        return out;
      }

      // The engine's global mean match, so that ITK sees the CBCT our demons see, with or
      // without a CUDA run before it.
      float EngineMeanShift(const BenchCase& c)
      {
        CpuBackend backend(0);
        backend.SetInputs(c.cbct, c.ct, c.valid);
        return static_cast<float>(GlobalMeanShift(backend));
      }
    }

    RunSummary RunItkSymmetricDemons(const BenchCase& c, const RunSummary& reference,
                                     double smoothingSigma)
    {
      using Demons = itk::SymmetricForcesDemonsRegistrationFilter<ItkImage, ItkImage, ItkField>;
      using MultiResolution =
        itk::MultiResolutionPDEDeformableRegistration<ItkImage, ItkImage, ItkField, float>;
      const ItkImage::Pointer fixed = ToItk(c.cbct, EngineMeanShift(c));
      const ItkImage::Pointer moving = ToItk(c.ct, 0);
      auto demons = Demons::New();
      demons->SmoothDisplacementFieldOn();
      demons->SetStandardDeviations(smoothingSigma);  // voxels of each level, as ours
      auto registration = MultiResolution::New();
      registration->SetRegistrationFilter(demons);
      const unsigned levels = static_cast<unsigned>(reference.levels.size());
      registration->SetNumberOfLevels(levels);
      std::vector<unsigned> iterations;
      for (const LevelSummary& level : reference.levels)  // coarsest first, as ITK wants
      {
        iterations.push_back(static_cast<unsigned>(level.iterations));
      }
      registration->SetNumberOfIterations(iterations.data());
      registration->SetFixedImage(fixed);
      registration->SetMovingImage(moving);

      const auto start = std::chrono::steady_clock::now();
      registration->Update();
      RunSummary summary;
      summary.backend = "itk";
      summary.mode = "symmetric-forces demons";
      summary.wallSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      summary.engineSeconds = summary.wallSeconds;
      summary.levels = reference.levels;
      for (LevelSummary& level : summary.levels)
      {
        level.msPerIteration = NAN;  // ITK reports no per-iteration times
      }

      // The test bed's grids have the identity direction: LPS components are the axes' ones.
      const ItkField* field = registration->GetOutput();
      const auto* vectors = field->GetBufferPointer();
      double sum = 0;
      size_t count = 0;
      for (size_t v = 0; v < c.valid.voxels.size(); v++)
      {
        if (c.valid.voxels[v])
        {
          double e2 = 0;
          for (int a = 0; a < 3; a++)
          {
            const double e = vectors[v][a] - c.truth.axis[a][v];
            e2 += e * e;
          }
          sum += std::sqrt(e2);
          count++;
        }
      }
      summary.meanTruthErrorMm = count ? sum / count : NAN;
      return summary;
    }
  }
}
