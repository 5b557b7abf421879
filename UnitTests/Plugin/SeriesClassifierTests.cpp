#include "SeriesClassifier.h"

#include "FakeStore.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    StoredSeries Series(const std::string& modality, const std::string& description, const std::string& manufacturer,
                        const std::string& station = "", const std::string& imageType = "ORIGINAL\\PRIMARY\\AXIAL")
    {
      StoredSeries s;
      s.modality = modality;
      s.seriesDescription = description;
      s.manufacturer = manufacturer;
      s.stationName = station;
      s.imageType = imageType;
      return s;
    }

    const OutputPredicate kNothingRecorded = [](const StoredSeries&) { return false; };
  }

  TEST(SeriesClassifier, DefaultRulesRecogniseVendorCbcts)
  {
    const CbctRules rules = DefaultConfiguration().cbct;
    // Varian OBI / TrueBeam exports, also after MIM's renaming, and Elekta XVI.
    EXPECT_TRUE(IsCbct(Series("CT", "CBCT Pelvis", "Varian Medical Systems", "TrueBeam1"), rules));
    EXPECT_TRUE(IsCbct(Series("CT", "Aligned CB07", "Varian Medical Systems / MIM Software"), rules));
    EXPECT_TRUE(IsCbct(Series("CT", "", "", "OBI_ROOM3"), rules));
    EXPECT_TRUE(IsCbct(Series("CT", "XVI Volume", "ELEKTA", "XVI5"), rules));
    EXPECT_TRUE(IsCbct(Series("CT", "Cone Beam CT", "Acme"), rules));
    EXPECT_TRUE(IsCbct(Series("CT", "kV", "Acme", "", "ORIGINAL\\PRIMARY\\CBCT"), rules));
  }

  TEST(SeriesClassifier, PlanningCtsAndOtherModalitiesAreNotCbcts)
  {
    const CbctRules rules = DefaultConfiguration().cbct;
    EXPECT_FALSE(IsCbct(Series("CT", "PANCREAS DI, iDose (3)", "Philips", "BigBore"), rules));
    EXPECT_FALSE(IsCbct(Series("CT", "Head&Neck 2.0 Planning", "SIEMENS", "CTAWP91934"), rules));
    EXPECT_FALSE(IsCbct(Series("CT", "Thorax CB", "GE MEDICAL SYSTEMS"), rules));  // "CB" alone is not a tag
    EXPECT_FALSE(IsCbct(Series("MR", "CBCT", "Varian Medical Systems"), rules));
    EXPECT_FALSE(IsCbct(Series("RTSTRUCT", "CBCT structures", "Varian Medical Systems"), rules));
  }

  TEST(SeriesClassifier, OwnOutputs)
  {
    StoredSeries corrected = Series("CT", "DISC corrected CBCT", kOwnManufacturer, "", "DERIVED\\SECONDARY\\AXIAL");
    EXPECT_TRUE(IsOwnOutput(corrected, kNothingRecorded));
    // Our manufacturer on an original series (e.g. a synthetic test CT) is not an output.
    StoredSeries synthetic = Series("CT", "Synthetic CT", kOwnManufacturer);
    EXPECT_FALSE(IsOwnOutput(synthetic, kNothingRecorded));
    EXPECT_TRUE(IsOwnOutput(synthetic, [](const StoredSeries&) { return true; }));
    // Renamed, made ORIGINAL, keeping the source's manufacturer: the equipment or the mark tells.
    StoredSeries renamed = Series("CT", "CBCT fx1", "Varian");
    renamed.contributingManufacturers = {kOwnManufacturer};
    EXPECT_TRUE(IsOwnOutput(renamed, kNothingRecorded));
    StoredSeries marked = Series("CT", "CBCT fx1", "Varian");
    marked.hasOutputMark = true;
    EXPECT_TRUE(IsOwnOutput(marked, kNothingRecorded));
  }

  TEST(SeriesClassifier, PrefersTheNewestCtReferencedByAnRtstruct)
  {
    FakeStore store;
    StoredSeries cbct = store.AddSeries("cbct", "p1", "CT", "CBCT day 3", "Varian Medical Systems", "20240310000000");
    store.AddSeries("ct-old", "p1", "CT", "Planning", "Philips", "20240101000000");
    store.AddSeries("ct-new", "p1", "CT", "Planning replan", "Philips", "20240201000000");
    store.AddSeries("ct-newest", "p1", "CT", "Diagnostic", "Philips", "20240301000000");
    store.AddSeries("cbct-2", "p1", "CT", "CBCT day 2", "Varian Medical Systems", "20240309000000");
    store.AddSeries("other", "p2", "CT", "Planning", "Philips", "20250101000000");
    store.AddStructureSet("rt-old", "p1", "1.2.3.ct-old", "20240102000000");
    store.AddStructureSet("rt-new-1", "p1", "1.2.3.ct-new", "20240202000000");
    store.AddStructureSet("rt-new-2", "p1", "1.2.3.ct-new", "20240205000000");

    const Configuration config = DefaultConfiguration();
    const auto series = store.ListPatientSeries("p1");
    const auto structureSets = store.ListPatientStructureSets("p1");
    PlanningCtChoice choice = ChoosePlanningCt(cbct, series, structureSets, config, kNothingRecorded);
    ASSERT_NE(nullptr, choice.ct);
    EXPECT_EQ("ct-new", choice.ct->id);
    ASSERT_NE(nullptr, choice.structureSet);
    EXPECT_EQ("rt-new-2", choice.structureSet->instanceId);

    // Without the preference: simply the newest CT that is not a CBCT.
    Configuration plain = config;
    plain.planningCt.preferStructureSetReference = false;
    choice = ChoosePlanningCt(cbct, series, structureSets, plain, kNothingRecorded);
    ASSERT_NE(nullptr, choice.ct);
    EXPECT_EQ("ct-newest", choice.ct->id);
  }

  TEST(SeriesClassifier, SkipsOwnOutputsOtherPatientsAndNonMatchingDescriptions)
  {
    FakeStore store;
    StoredSeries cbct = store.AddSeries("cbct", "p1", "CT", "CBCT", "Varian Medical Systems");
    store.AddSeries("ct", "p1", "CT", "Planning", "Philips", "20240101000000");
    store.AddSeries("ours", "p1", "CT", "Resampled", "Philips", "20240601000000");
    store.AddSeries("other", "p2", "CT", "Planning", "Philips", "20250101000000");

    const OutputPredicate ours = [](const StoredSeries& s) { return s.id == "ours"; };
    const auto all = store.ListPatientSeries("p1");
    PlanningCtChoice choice = ChoosePlanningCt(cbct, all, {}, DefaultConfiguration(), ours);
    ASSERT_NE(nullptr, choice.ct);
    EXPECT_EQ("ct", choice.ct->id);
    EXPECT_EQ(nullptr, choice.structureSet);

    Configuration strict = DefaultConfiguration();
    strict.planningCt.seriesDescription = MakePattern("^RTPLAN CT$", "test");
    EXPECT_EQ(nullptr, ChoosePlanningCt(cbct, all, {}, strict, ours).ct);

    // Candidates of another patient never qualify, even when passed in.
    const auto others = store.ListPatientSeries("p2");
    EXPECT_EQ(nullptr, ChoosePlanningCt(cbct, others, {}, DefaultConfiguration(), ours).ct);
  }

  TEST(SeriesClassifier, EvidenceNamesTheMatchingRule)
  {
    const CbctRules rules = DefaultConfiguration().cbct;
    EXPECT_EQ("SeriesDescription \"CBCT Pelvis\"", CbctEvidence(Series("CT", "CBCT Pelvis", "Philips"), rules));
    EXPECT_EQ("StationName \"OBI_ROOM3\"", CbctEvidence(Series("CT", "", "", "OBI_ROOM3"), rules));
    EXPECT_EQ("", CbctEvidence(Series("CT", "Planning", "Philips", "CTSIM1"), rules));
    EXPECT_EQ("", CbctEvidence(Series("MR", "CBCT", "Varian"), rules));
    const std::string long_(5000, 'x');
    EXPECT_LT(CbctEvidence(Series("CT", "CBCT " + long_, ""), rules).size(), 200u);
  }

  TEST(SeriesClassifier, DiscOutputsByTheirOwnAttributes)
  {
    const OutputDescriptions outputs;
    const std::string derived = "DERIVED\\SECONDARY\\AXIAL";
    // The corrected CBCT keeps its source's Manufacturer: its description and Image Type tell.
    EXPECT_NE("", DiscOutputEvidence(Series("CT", "DISC corrected CBCT of CBCT fx1 (series 2)", "Varian", "", derived),
                                     outputs));
    EXPECT_NE("", DiscOutputEvidence(Series("CT", "anything", kOwnManufacturer, "", derived), outputs));
    EXPECT_EQ("", DiscOutputEvidence(Series("CT", "DISC corrected CBCT of CBCT fx1", "Varian"), outputs));  // ORIGINAL
    EXPECT_EQ("", DiscOutputEvidence(Series("CT", "MPR of CBCT", "Varian", "", derived), outputs));
  }
}
