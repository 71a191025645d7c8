// The operating envelope: --mass-range parsing and the widened, re-centred mass bound.
#include <gtest/gtest.h>

#include <stdexcept>

#include "pneumo/tune/envelope.hpp"
#include "support/paper_model.hpp"

namespace pneumo::tune {
namespace {

TEST(MassRange, Parses) {
  const MassRange r = ParseMassRange("15:50");
  EXPECT_EQ(r.lo_kg, 15.0);
  EXPECT_EQ(r.hi_kg, 50.0);
  EXPECT_EQ(ParseMassRange("27:27").hi_kg, 27.0);
}

TEST(MassRange, RefusesWhatIsNotARange) {
  for (const char* bad : {"", "15", "50:15", "0:10", "-5:10", "a:10", "15:50kg", "nan:20", "15:inf", "15:50:60"})
    EXPECT_THROW(ParseMassRange(bad), std::invalid_argument) << bad;
}

TEST(WidenMass, TheBoxCoversTheUnionAndTheNominalIsItsMiddle) {
  model::Model m = test::PaperModel();
  m.mechanics.mass_kg = 22.0;
  model::UncertaintyBox box;
  box.mass_rel = 0.25;  // 16.5 .. 27.5 kg
  const double viscous = box.viscous_rel;
  WidenMass({15.0, 50.0}, &m, &box);
  EXPECT_DOUBLE_EQ(m.mechanics.mass_kg, 32.5);           // (15 + 50) / 2
  EXPECT_DOUBLE_EQ(box.mass_rel, 35.0 / 65.0);           // (50 - 15) / (50 + 15)
  const MassRange r = BoxMassRange(m, box);
  EXPECT_NEAR(r.lo_kg, 15.0, 1e-12);
  EXPECT_NEAR(r.hi_kg, 50.0, 1e-12);
  EXPECT_EQ(box.viscous_rel, viscous);                   // only the mass changes
}

TEST(WidenMass, ANarrowerRangeKeepsTheIdentifiedOne) {
  model::Model m = test::PaperModel();
  m.mechanics.mass_kg = 22.0;
  model::UncertaintyBox box;
  box.mass_rel = 0.25;  // 16.5 .. 27.5 kg
  WidenMass({20.0, 30.0}, &m, &box);                     // union: 16.5 .. 30
  const MassRange r = BoxMassRange(m, box);
  EXPECT_NEAR(r.lo_kg, 16.5, 1e-12);
  EXPECT_NEAR(r.hi_kg, 30.0, 1e-12);
}

}  // namespace
}  // namespace pneumo::tune
