// The CUDA back end against the CPU back end on the same inputs: every step alone, then whole
// registrations. They evaluate the same formulas (PointwiseMath.h) with the same rounding
// (no FMA contraction on the device), so they may differ only by float reassociation: the
// order of double sums (running box sums vs direct patch sums, atomic reductions) and the
// last ulp of expf. Rounding can flip a voxel that sits on a threshold (the mask's a and
// |W - S| bounds, the demons' minimum difference), and the fill and the Gaussian spread a flip
// to its neighbours: the tolerances below are stated for that.
#include "CudaTestPair.h"

#include "Exception.h"
#include "Pyramid.h"
#include "Registration.h"
#include "backends/IBackend.h"
#include "backends/cuda/CudaBackend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

namespace disc
{
  namespace
  {
    struct Difference
    {
      double max = 0;
      double mean = 0;
      double fractionAbove = 0;  // share of compared voxels differing by more than `threshold`
    };

    Difference Compare(const std::vector<float>& a, const std::vector<float>& b,
                       double threshold)
    {
      Difference d;
      size_t above = 0;
      for (size_t v = 0; v < a.size(); v++)
      {
        const double e = std::abs(static_cast<double>(a[v]) - b[v]);
        d.max = std::max(d.max, e);
        d.mean += e;
        above += e > threshold ? 1 : 0;
      }
      d.mean /= static_cast<double>(a.size());
      d.fractionAbove = static_cast<double>(above) / a.size();
      return d;
    }

    // Largest per-voxel |u_cpu - u_cuda| (mm, vector norm) and its mean.
    Difference CompareFields(const DisplacementField& a, const DisplacementField& b)
    {
      Difference d;
      const size_t n = a.axis[0].size();
      for (size_t v = 0; v < n; v++)
      {
        double e2 = 0;
        for (int c = 0; c < 3; c++)
        {
          const double e = a.axis[c][v] - b.axis[c][v];
          e2 += e * e;
        }
        d.max = std::max(d.max, std::sqrt(e2));
        d.mean += std::sqrt(e2);
      }
      d.mean /= static_cast<double>(n);
      return d;
    }

    void Report(const char* what, const Difference& d)
    {
      std::cout << "  " << what << ": max " << d.max << ", mean " << d.mean << ", above "
                << 100 * d.fractionAbove << "%\n";
    }

    class CpuVsCuda : public ::testing::Test
    {
    protected:
      void SetUp() override
      {
        std::string reason;
        if (!CudaDeviceUsable(reason))
        {
          GTEST_SKIP() << "no usable CUDA device: " << reason;
        }
        cpu_ = CreateCpuBackend();
        cuda_ = CreateCudaBackend(LogSink());
      }

      std::unique_ptr<IBackend> cpu_;
      std::unique_ptr<IBackend> cuda_;
    };

    const std::array<int, 3> kSize{{48, 44, 20}};
    const Vec3 kSpacing{{1.6, 1.6, 2.5}};
  }

  TEST(CudaMemory, A512x512x136CaseNeedsLessThan2GB)
  {
    Geometry g;
    g.size = {{512, 512, 136}};
    const size_t bytes = CudaDeviceBytesNeeded(g);
    EXPECT_LT(bytes, size_t(2) << 30);
    // At least the images the iteration cannot do without: inputs, W, S', a, b and the field.
    EXPECT_GT(bytes, g.VoxelCount() * (9 + 16 + 12));
  }

  TEST(CudaDevice, ReportsWhyOrWhichDevice)
  {
    std::string reason;
    const bool usable = CudaDeviceUsable(reason);
    EXPECT_FALSE(reason.empty());
    if (!usable)
    {
      EXPECT_THROW(CreateCudaBackend(LogSink()), Exception);
    }
  }

  TEST_F(CpuVsCuda, RefusesAVolumeThatDoesNotFitTheDevice)
  {
    Geometry g;
    g.size = {{4096, 4096, 4096}};  // about 3 TB of device memory
    Image huge;
    huge.geometry = g;
    Mask valid;
    valid.geometry = g;
    try
    {
      cuda_->SetInputs(huge, huge, valid);
      FAIL() << "SetInputs accepted a volume larger than the device";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(e.GetKind(), ErrorKind::Device);
      EXPECT_NE(std::string(e.what()).find("GPU memory"), std::string::npos) << e.what();
    }
  }

  // Uploads and downloads go through page-locked chunks of 8 MiB: images of two chunks and a
  // part (and a mask of less than one) come back exactly as they went in, into host memory the
  // back end prepared during the level (all of it by default, only the field's with the hint
  // below: the other downloads allocate their own).
  TEST_F(CpuVsCuda, ImagesOfSeveralStagingChunksRoundTripExactly)
  {
    Geometry g;
    g.size = {{200, 200, 133}};  // 21.3 MB of floats
    Image fixed(g), moving(g);
    Mask valid(g, 1);
    for (size_t v = 0; v < fixed.voxels.size(); v++)
    {
      fixed.voxels[v] = static_cast<float>(v % 65521) - 1000.25f;
      moving.voxels[v] = static_cast<float>(v % 4093) * 0.5f;
      valid.voxels[v] = v % 7 != 0;
    }
    DownloadSet fieldOnly;
    fieldOnly.warped = fieldOnly.corrected = fieldOnly.maps = false;
    for (const bool hint : {false, true})
    {
      SCOPED_TRACE(hint);
      if (hint)
      {
        cuda_ = CreateCudaBackend(LogSink());
        cuda_->ExpectDownloads(fieldOnly);
      }
      cuda_->SetInputs(fixed, moving, valid);
      cuda_->BeginLevel(g, 1);
      EXPECT_EQ(cuda_->ReadStats().validCount,
                static_cast<double>(std::count(valid.voxels.begin(), valid.voxels.end(), 1)));
      EXPECT_EQ(cuda_->DownloadCorrected().voxels, fixed.voxels);  // S before any correction
      cuda_->WarpMoving();  // a zero field samples M at the voxel centres
      EXPECT_EQ(cuda_->DownloadWarped().voxels, moving.voxels);
      EXPECT_EQ(cuda_->DownloadA().voxels, std::vector<float>(fixed.voxels.size(), 1.0f));
      const DisplacementField field = cuda_->DownloadField();
      for (int c = 0; c < 3; c++)
      {
        EXPECT_EQ(field.axis[c], std::vector<float>(fixed.voxels.size(), 0.0f));
      }
    }
  }

  TEST_F(CpuVsCuda, PreparationStepsAgree)
  {
    const test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, true);
    for (auto* backend : {cpu_.get(), cuda_.get()})
    {
      backend->SetInputs(pair.cbct, pair.ct, pair.valid);
    }
    const auto meansCpu = cpu_->ValidMeans();
    const auto meansCuda = cuda_->ValidMeans();
    EXPECT_NEAR(meansCpu[0], meansCuda[0], 1e-9 * std::abs(meansCpu[0]) + 1e-9);
    EXPECT_NEAR(meansCpu[1], meansCuda[1], 1e-9 * std::abs(meansCpu[1]) + 1e-9);
    const float shift = static_cast<float>(meansCpu[1] - meansCpu[0]);
    cpu_->ShiftFixed(shift);
    cuda_->ShiftFixed(shift);
    // The median is one element of the same sorted set; only the patch sums' rounding differs.
    const double medianCpu = cpu_->MedianPatchRatio({{1, 1, 1}});
    const double medianCuda = cuda_->MedianPatchRatio({{1, 1, 1}});
    EXPECT_GT(medianCpu, 0.3);
    EXPECT_NEAR(medianCpu, medianCuda, 1e-6 * medianCpu);
  }

  TEST_F(CpuVsCuda, MedianLeavesOutFlatCtPatches)
  {
    test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, true);
    for (float& v : pair.ct.voxels)
    {
      v = v < -900 ? -1000.0f : v;  // air clamped, as some scanners export it: a = 0 there
    }
    for (auto* backend : {cpu_.get(), cuda_.get()})
    {
      backend->SetInputs(pair.cbct, pair.ct, pair.valid);
    }
    const double medianCpu = cpu_->MedianPatchRatio({{1, 1, 1}});
    const double medianCuda = cuda_->MedianPatchRatio({{1, 1, 1}});
    EXPECT_GT(medianCpu, 0.3);
    EXPECT_NEAR(medianCpu, medianCuda, 1e-6 * medianCpu);
  }

  TEST_F(CpuVsCuda, EveryStepOfAnIterationAgrees)
  {
    const test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, true);
    CorrectionSettings settings;
    settings.hu0 = 100;
    settings.aMin = 0.5f;
    settings.aMax = 1.5f;
    const Geometry& full = pair.cbct.geometry;
    for (auto* backend : {cpu_.get(), cuda_.get()})
    {
      backend->SetInputs(pair.cbct, pair.ct, pair.valid);
      backend->ShiftFixed(-20);
    }
    int mostFillPasses = 0;
    for (int shrink : {2, 1})
    {
      SCOPED_TRACE(shrink);
      for (auto* backend : {cpu_.get(), cuda_.get()})
      {
        backend->BeginLevel(LevelGeometry(full, shrink), shrink);
      }
      EXPECT_EQ(cpu_->ReadStats().validCount, cuda_->ReadStats().validCount);
      EXPECT_LT(Compare(cpu_->DownloadCorrected().voxels, cuda_->DownloadCorrected().voxels, 0).max,
                1e-3);  // the level's block-averaged CBCT
      // The field resampled from the coarser level (zero on the first).
      EXPECT_LT(CompareFields(cpu_->DownloadField(), cuda_->DownloadField()).max, 1e-4);
      for (int iteration = 0; iteration < 3; iteration++)
      {
        for (auto* backend : {cpu_.get(), cuda_.get()})
        {
          backend->WarpMoving();
        }
        const Difference warped =
          Compare(cpu_->DownloadWarped().voxels, cuda_->DownloadWarped().voxels, 0.02);
        Report("deformed CT (HU)", warped);
        EXPECT_LT(warped.max, 1.0);
        EXPECT_LT(warped.mean, 1e-3);
        for (auto* backend : {cpu_.get(), cuda_.get()})
        {
          backend->CorrectIntensity(settings);
        }
        const Difference a = Compare(cpu_->DownloadA().voxels, cuda_->DownloadA().voxels, 1e-3);
        const Difference b = Compare(cpu_->DownloadB().voxels, cuda_->DownloadB().voxels, 0.5);
        const Difference corrected = Compare(cpu_->DownloadCorrected().voxels,
                                             cuda_->DownloadCorrected().voxels, 0.5);
        Report("a", a);
        Report("b (HU)", b);
        Report("corrected (HU)", corrected);
        // A patch whose a or |W - S| sits on a threshold may flip, and the fill spreads a
        // flipped voxel over its 7x7x3 neighbourhood; such voxels stay rare (seen on an H200:
        // up to 0.31% of b).
        EXPECT_LT(a.fractionAbove, 5e-3);
        EXPECT_LT(b.fractionAbove, 5e-3);
        EXPECT_LT(corrected.fractionAbove, 5e-3);
        EXPECT_LT(corrected.mean, 0.01);
        for (auto* backend : {cpu_.get(), cuda_.get()})
        {
          backend->UpdateField(ForceType::Double, true, 1.0f);
          backend->SmoothField(1.5);
        }
        const IterationStats sc = cpu_->ReadStats(), sg = cuda_->ReadStats();
        EXPECT_GT(sc.maskedCount, 0);
        mostFillPasses = std::max(mostFillPasses, sc.fillPasses);
        EXPECT_NEAR(sc.maskedCount, sg.maskedCount, 2e-3 * sc.validCount);
        EXPECT_NEAR(sc.fillPasses, sg.fillPasses, 1);
        EXPECT_EQ(sc.unfilledCount, sg.unfilledCount);
        EXPECT_NEAR(sc.sumUpdate, sg.sumUpdate, 1e-3 * sc.sumUpdate);
        EXPECT_NEAR(sc.sumField, sg.sumField, 1e-3 * sc.sumField + 1e-9);
        EXPECT_NEAR(sc.sumA, sg.sumA, 1e-4 * sc.sumA);
        EXPECT_NEAR(sc.sumB, sg.sumB, 1e-3 * std::abs(sc.sumB) + 1e-2 * sc.validCount);
        // A voxel whose |W - S'| sits on the demons' minimum difference may get an update in
        // one back end only; the Gaussian spreads it over its footprint (seen on an H200: one
        // such voxel moved the field by 0.011 mm, and the next level started 0.057 mm apart).
        // A wrong kernel moves the mean, which stays at rounding level otherwise.
        const Difference field = CompareFields(cpu_->DownloadField(), cuda_->DownloadField());
        Report("field (mm)", field);
        EXPECT_LT(field.max, 0.1);
        EXPECT_LT(field.mean, 2e-4);
      }
    }
    EXPECT_GE(mostFillPasses, 2);  // the gas pocket takes more than one Jacobi pass
  }

  // The generic coefficient kernel (patch radius 2) and fill radii beyond the default (6, 6, 3
  // and 10, 10, 10: a box reaching across the 32-voxel words of the fill's bit masks).
  TEST_F(CpuVsCuda, NonDefaultPatchAndFillRadiiAgree)
  {
    const test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, true);
    const Geometry& full = pair.cbct.geometry;
    for (const auto& radii : {std::array<std::array<int, 3>, 2>{{{{2, 2, 2}}, {{3, 3, 1}}}},
                              std::array<std::array<int, 3>, 2>{{{{1, 1, 1}}, {{6, 6, 3}}}},
                              std::array<std::array<int, 3>, 2>{{{{1, 1, 1}}, {{10, 10, 10}}}}})
    {
      SCOPED_TRACE(radii[0][0] * 100 + radii[1][0]);
      CorrectionSettings settings;
      settings.patchRadius = radii[0];
      settings.fillRadius = radii[1];
      settings.hu0 = 60;  // many masked voxels, so that the fill has work
      for (auto* backend : {cpu_.get(), cuda_.get()})
      {
        backend->SetInputs(pair.cbct, pair.ct, pair.valid);
        backend->BeginLevel(LevelGeometry(full, 1), 1);
        backend->WarpMoving();
        backend->CorrectIntensity(settings);
      }
      const IterationStats sc = cpu_->ReadStats(), sg = cuda_->ReadStats();
      EXPECT_GT(sc.maskedCount, 0.05 * sc.validCount);
      EXPECT_NEAR(sc.maskedCount, sg.maskedCount, 2e-3 * sc.validCount);
      EXPECT_NEAR(sc.fillPasses, sg.fillPasses, 1);
      EXPECT_EQ(sc.unfilledCount, sg.unfilledCount);
      const Difference a = Compare(cpu_->DownloadA().voxels, cuda_->DownloadA().voxels, 1e-3);
      const Difference corrected = Compare(cpu_->DownloadCorrected().voxels,
                                           cuda_->DownloadCorrected().voxels, 0.5);
      Report("a", a);
      Report("corrected (HU)", corrected);
      EXPECT_LT(a.fractionAbove, 2e-3);
      EXPECT_LT(corrected.fractionAbove, 2e-3);
    }
  }

  namespace
  {
    // The test pair with a fill that needs many passes and cannot reach everything: a CBCT
    // slab across the field of view 400 HU off the CT (masked by |W - S| > HU0 before DIR,
    // filled from its two sides only), and a masked island of valid voxels walled off by
    // invalid ones wider than the fill radius (never reached: a = 1, b = 0 stay).
    struct FillCase
    {
      test::CudaTestPair pair;
      std::vector<size_t> island;
    };

    FillCase MakeFillCase(const std::array<int, 3>& fillRadius)
    {
      FillCase c{test::MakeCudaTestPair(kSize, kSpacing, true), {}};
      const Geometry& g = c.pair.cbct.geometry;
      const std::array<int, 3> low{{20, 16, 8}}, high{{27, 23, 11}};  // the island
      for (int k = 0; k < kSize[2]; k++)
      {
        for (int j = 0; j < kSize[1]; j++)
        {
          for (int i = 0; i < kSize[0]; i++)
          {
            const size_t v = g.Index(i, j, k);
            const std::array<int, 3> at{{i, j, k}};
            bool inIsland = true, inWall = true;
            for (int axis = 0; axis < 3; axis++)
            {
              inIsland = inIsland && at[axis] >= low[axis] && at[axis] <= high[axis];
              inWall = inWall && at[axis] >= low[axis] - fillRadius[axis] - 1 &&
                       at[axis] <= high[axis] + fillRadius[axis] + 1;
            }
            if (inIsland)
            {
              c.pair.valid.voxels[v] = 1;
              c.pair.cbct.voxels[v] = c.pair.ct.voxels[v] + 500;
              c.island.push_back(v);
            }
            else if (inWall)
            {
              c.pair.valid.voxels[v] = 0;
            }
            else if (i >= 4 && i <= 19 && c.pair.valid.voxels[v])
            {
              c.pair.cbct.voxels[v] = c.pair.ct.voxels[v] + 400;
            }
          }
        }
      }
      return c;
    }
  }

  // The fill's passes, its unreachable voxels and both of its averages (weighted, and plain
  // where every weight underflows: h = 1e-3 HU) on the same masks in both back ends.
  TEST_F(CpuVsCuda, FillOverManyPassesAndUnreachableVoxelsAgrees)
  {
    for (const float h : {100.0f, 1e-3f})
    {
      for (const auto& radius : {std::array<int, 3>{{3, 3, 1}}, std::array<int, 3>{{1, 2, 2}}})
      {
        SCOPED_TRACE(std::to_string(h) + " " + std::to_string(radius[0]));
        const FillCase c = MakeFillCase(radius);
        CorrectionSettings settings;
        settings.fillRadius = radius;
        settings.fillH = h;
        for (auto* backend : {cpu_.get(), cuda_.get()})
        {
          backend->SetInputs(c.pair.cbct, c.pair.ct, c.pair.valid);
          backend->BeginLevel(c.pair.cbct.geometry, 1);
          backend->WarpMoving();
          backend->CorrectIntensity(settings);
        }
        const IterationStats sc = cpu_->ReadStats(), sg = cuda_->ReadStats();
        std::cout << "  masked " << sc.maskedCount << ", passes " << sc.fillPasses
                  << ", unfilled " << sc.unfilledCount << "\n";
        EXPECT_GE(sc.fillPasses, 3);
        EXPECT_GE(sc.unfilledCount, static_cast<double>(c.island.size()));
        // A voxel whose a sits on a bound of the mask may flip and lengthen a chain of passes
        // by one; the island's voxels cannot flip (500 HU off the CT, walled off).
        EXPECT_NEAR(sc.fillPasses, sg.fillPasses, 1);
        EXPECT_EQ(sc.unfilledCount, sg.unfilledCount);
        EXPECT_NEAR(sc.maskedCount, sg.maskedCount, 2e-3 * sc.validCount);
        const Image aCpu = cpu_->DownloadA(), aCuda = cuda_->DownloadA();
        const Image bCuda = cuda_->DownloadB();
        for (size_t v : c.island)
        {
          ASSERT_EQ(aCuda.voxels[v], 1.0f);
          ASSERT_EQ(bCuda.voxels[v], 0.0f);
        }
        const Difference a = Compare(aCpu.voxels, aCuda.voxels, 1e-3);
        const Difference b = Compare(cpu_->DownloadB().voxels, bCuda.voxels, 0.5);
        Report("a", a);
        Report("b (HU)", b);
        EXPECT_LT(a.fractionAbove, 2e-3);
        EXPECT_LT(b.fractionAbove, 2e-3);
      }
    }
  }

  TEST_F(CpuVsCuda, FillRadiusBeyondTheBitMaskWindowIsRefused)
  {
    const test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, true);
    cuda_->SetInputs(pair.cbct, pair.ct, pair.valid);
    cuda_->BeginLevel(pair.cbct.geometry, 1);
    cuda_->WarpMoving();
    CorrectionSettings settings;
    settings.fillRadius = {{33, 1, 1}};
    try
    {
      cuda_->CorrectIntensity(settings);
      FAIL() << "a fill radius of 33 along x was accepted";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(e.GetKind(), ErrorKind::BadParameter);
    }
  }

  namespace
  {
    struct Runs
    {
      RegistrationResult cpu;
      RegistrationResult cuda;
    };

    Runs RegisterOnBoth(IBackend& cpu, IBackend& cuda, const RegistrationParams& params,
                        const test::CudaTestPair& pair)
    {
      const RegistrationInputs inputs{&pair.cbct, &pair.ct, &pair.valid};
      Runs runs;
      runs.cpu = DeformableRegistration(params, cpu).Run(inputs, RunContext());
      runs.cuda = DeformableRegistration(params, cuda).Run(inputs, RunContext());
      return runs;
    }

    // How far two registrations may differ through float reassociation and the threshold
    // flips it causes (fractions: share of voxels differing by more than 1 HU).
    struct Agreement
    {
      double fieldMax = 0.05;  // mm
      double fieldMean = 5e-4;  // mm
      double warpedFlips = 1e-3;
      double correctedFlips = 2e-3;
      double correctedMean = 0.01;  // HU
    };

    void ExpectSameRegistration(const Runs& runs, const Agreement& tolerance)
    {
      const Difference field = CompareFields(runs.cpu.field, runs.cuda.field);
      const Difference warped =
        Compare(runs.cpu.deformedMoving.voxels, runs.cuda.deformedMoving.voxels, 1.0);
      const Difference corrected =
        Compare(runs.cpu.correctedFixed.voxels, runs.cuda.correctedFixed.voxels, 1.0);
      Report("field (mm)", field);
      Report("deformed CT (HU)", warped);
      Report("corrected CBCT (HU)", corrected);
      EXPECT_EQ(runs.cuda.backend, "cuda");
      EXPECT_LT(field.max, tolerance.fieldMax);
      EXPECT_LT(field.mean, tolerance.fieldMean);
      EXPECT_LT(warped.fractionAbove, tolerance.warpedFlips);
      EXPECT_LT(corrected.fractionAbove, tolerance.correctedFlips);
      EXPECT_LT(corrected.mean, tolerance.correctedMean);
      EXPECT_DOUBLE_EQ(runs.cpu.deltaHU, runs.cuda.deltaHU);
    }
  }

  TEST_F(CpuVsCuda, DiscRegistrationWithFixedIterationsAgrees)
  {
    const test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, true);
    RegistrationParams params;
    params.maxIterationsPerLevel = 25;
    params.stopWindow = 1000;  // never stops early: both run the same iterations
    const Runs runs = RegisterOnBoth(*cpu_, *cuda_, params, pair);
    EXPECT_NEAR(runs.cpu.medianA, runs.cuda.medianA, 1e-6 * runs.cpu.medianA);
    // Over 50 iterations a few voxels whose patch sits on a threshold of xi flip in one back
    // end only (seen: 1 in 10^4 of the corrected CBCT); the field moves there by < 0.01 mm.
    ExpectSameRegistration(runs, Agreement());
    ASSERT_EQ(runs.cpu.log.size(), runs.cuda.log.size());
    for (size_t r = 0; r < runs.cpu.log.size(); r++)
    {
      EXPECT_NEAR(runs.cpu.log[r].meanA, runs.cuda.log[r].meanA, 1e-3) << "record " << r;
    }
  }

  TEST_F(CpuVsCuda, DemonsRegistrationWithFixedIterationsAgrees)
  {
    const test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, false);
    RegistrationParams params;
    params.mode = Mode::Demons;
    params.maxIterationsPerLevel = 25;
    params.stopWindow = 1000;
    const Runs runs = RegisterOnBoth(*cpu_, *cuda_, params, pair);
    Agreement tolerance;  // no correction mask to flip: rounding only
    tolerance.fieldMax = 1e-3;
    tolerance.fieldMean = 1e-4;
    ExpectSameRegistration(runs, tolerance);
  }

  // Graph replay and kernel-by-kernel launches queue the same kernels on the same data.
  TEST_F(CpuVsCuda, GraphsChangeNothing)
  {
    const test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, true);
    RegistrationParams params;
    params.maxIterationsPerLevel = 40;  // more than one batch per level
    std::vector<std::string> warnings;
    auto launched = CreateCudaBackend(LogSink(), false);
    auto graphs = CreateCudaBackend([&](LogLevel level, const std::string& message) {
      if (level != LogLevel::Info)
      {
        warnings.push_back(message);
      }
    });
    const RegistrationInputs inputs{&pair.cbct, &pair.ct, &pair.valid};
    const RegistrationResult one = DeformableRegistration(params, *launched).Run(inputs, RunContext());
    const RegistrationResult two = DeformableRegistration(params, *graphs).Run(inputs, RunContext());
    EXPECT_TRUE(warnings.empty()) << warnings.front();  // the capture worked
    EXPECT_EQ(one.iterationsPerLevel, two.iterationsPerLevel);
    const Difference field = CompareFields(one.field, two.field);
    Report("field (mm)", field);
    EXPECT_LT(field.max, 1e-5);  // only the atomic sums' order may differ
  }

  // Without smoothing an iteration swaps the CUDA field's slot sets an odd number of times, so
  // the iterations a batch skips after the rule fired must not leave the stale set current.
  // An epsilon that always holds makes the rule fire at the first full window: windows 3 to 6
  // end the batches after odd and even numbers of skipped iterations.
  TEST_F(CpuVsCuda, AStopInsideABatchKeepsTheLastFieldWithoutSmoothing)
  {
    const test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, false);
    for (int window = 3; window <= 6; window++)
    {
      SCOPED_TRACE(window);
      RegistrationParams params;
      params.mode = Mode::Demons;
      params.smoothingSigma = 0;
      params.maxIterationsPerLevel = 12;
      params.stopWindow = window;
      params.fullLevelStopWindow = 0;  // the same short window on both levels
      params.stopEpsilon = 1e9;
      const Runs runs = RegisterOnBoth(*cpu_, *cuda_, params, pair);
      EXPECT_EQ(runs.cpu.iterationsPerLevel, runs.cuda.iterationsPerLevel);
      EXPECT_LT(runs.cuda.iterationsPerLevel[0], params.maxIterationsPerLevel);  // it did stop
      const Difference field = CompareFields(runs.cpu.field, runs.cuda.field);
      Report("field (mm)", field);
      EXPECT_LT(field.max, 0.01);  // a stale field would be a whole update step off
    }
  }

  TEST_F(CpuVsCuda, StoppingRuleEndsTheLevelsAtTheSameIteration)
  {
    const test::CudaTestPair pair = test::MakeCudaTestPair(kSize, kSpacing, true);
    RegistrationParams params;  // defaults: l(k-10) - l(k) <= 1e-4, up to 300 per level
    const Runs runs = RegisterOnBoth(*cpu_, *cuda_, params, pair);
    ASSERT_EQ(runs.cpu.iterationsPerLevel.size(), runs.cuda.iterationsPerLevel.size());
    for (size_t level = 0; level < runs.cpu.iterationsPerLevel.size(); level++)
    {
      std::cout << "  level " << level << ": cpu " << runs.cpu.iterationsPerLevel[level]
                << ", cuda " << runs.cuda.iterationsPerLevel[level] << " iterations\n";
      // l(k) is a ratio of sums that agree to ~1e-6 until a voxel flips; near the stop,
      // l(k-10) - l(k) falls slowly through 1e-4, so a small change of l moves the stop by a
      // few iterations (seen on an H200: 221 and 223 of 300).
      const int cpu = runs.cpu.iterationsPerLevel[level];
      EXPECT_NEAR(cpu, runs.cuda.iterationsPerLevel[level], 1 + 0.02 * cpu);
    }
    // Up to a few more iterations in one back end: the fields and corrections differ by
    // those steps too (seen: 0.052 mm max, 0.0025 mm mean, 0.5% of the corrected CBCT).
    Agreement tolerance;
    tolerance.fieldMax = 0.2;
    tolerance.fieldMean = 0.01;
    tolerance.warpedFlips = 5e-3;
    tolerance.correctedFlips = 1e-2;
    tolerance.correctedMean = 0.2;
    ExpectSameRegistration(runs, tolerance);
  }
}
