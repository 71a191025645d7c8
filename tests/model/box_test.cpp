#include "pneumo/model/box.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

namespace pneumo::model {
namespace {

Model FlowModel() {
  Model m;
  m.flow.P = {{1e-4, -2e-5, 3e-6}, {1e-3, -1e-4}, {2e-4, 1e-4}};
  m.flow.N = {{2e-4, 1e-5}, {9e-4}, {3e-4, 1e-4, -1e-6}};
  return m;
}

double Evaluate(const std::vector<double>& c, double p_bar) {
  double value = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) value = value * p_bar + *it;
  return value;
}

TEST(BoxContains, AcceptsTheNominalPoint) {
  EXPECT_TRUE(Contains(UncertaintyBox{}, Perturbation{}));
  EXPECT_TRUE(Contains(UncertaintyBox{}, Perturbation{}, /*fraction=*/0.0));
}

TEST(BoxContains, AcceptsEveryCornerOfTableI) {
  const UncertaintyBox box;  // Table I: viscous 0.2, dry 0.9, phi 0.15, psi 0.05, mass 0.5
  for (double sign : {-1.0, 1.0}) {
    Perturbation p;
    p.mass = 1.0 + sign * 0.5;
    p.viscous = 1.0 + sign * 0.2;
    p.dry_friction = 1.0 + sign * 0.9;
    p.phi_P = p.phi_N = 1.0 + sign * 0.15;
    p.psi_P = p.psi_N = 1.0 + sign * 0.05;
    EXPECT_TRUE(Contains(box, p)) << sign;
  }
}

TEST(BoxContains, RejectsEachFactorJustOutside) {
  const UncertaintyBox box;
  const double eps = 1e-9;
  std::vector<Perturbation> outside(7);
  outside[0].mass = 1.5 + eps;
  outside[1].viscous = 0.8 - eps;
  outside[2].dry_friction = 0.1 - eps;
  outside[3].phi_P = 1.15 + eps;
  outside[4].phi_N = 0.85 - eps;
  outside[5].psi_P = 1.05 + eps;
  outside[6].psi_N = 0.95 - eps;
  for (std::size_t i = 0; i < outside.size(); ++i) EXPECT_FALSE(Contains(box, outside[i])) << i;
}

TEST(BoxContains, ScalesTheBoxByFraction) {
  const UncertaintyBox box;
  Perturbation p;
  p.mass = 1.3;  // inside 0.5 * 1.0, outside 0.5 * 0.5
  EXPECT_TRUE(Contains(box, p, /*fraction=*/1.0));
  EXPECT_TRUE(Contains(box, p, /*fraction=*/0.6));
  EXPECT_FALSE(Contains(box, p, /*fraction=*/0.5));
  p.mass = 1.0 + 0.5 * 0.6;  // on the edge, up to rounding
  EXPECT_TRUE(Contains(box, p, /*fraction=*/0.6));
}

TEST(BoxContains, BoundsTheLeakageOffsetsByPhiAbsScaledByFraction) {
  UncertaintyBox box;
  Perturbation p;
  p.phi_N_offset_kg_per_s = 2e-5;
  EXPECT_FALSE(Contains(box, p));  // phi_abs 0: no offset at all
  box.phi_abs_kg_per_s = 4e-5;
  EXPECT_TRUE(Contains(box, p));
  EXPECT_TRUE(Contains(box, p, /*fraction=*/0.5));
  EXPECT_FALSE(Contains(box, p, /*fraction=*/0.49));
  p.phi_N_offset_kg_per_s = 0.0;
  p.phi_P_offset_kg_per_s = -4.01e-5;
  EXPECT_FALSE(Contains(box, p));
}

TEST(BoxContains, RejectsNonFiniteFactorsAndNegativeFractions) {
  Perturbation p;
  p.psi_N = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Contains(UncertaintyBox{}, p));
  EXPECT_THROW(Contains(UncertaintyBox{}, Perturbation{}, /*fraction=*/-0.1),
               std::invalid_argument);
}

TEST(BoxPerturbed, IsTheNominalModelForUnitFactors) {
  const Model nominal = FlowModel();
  const Model same = Perturbed(nominal, Perturbation{});
  EXPECT_EQ(same.mechanics.mass_kg, nominal.mechanics.mass_kg);
  EXPECT_EQ(same.flow.P.phi_kg_per_s, nominal.flow.P.phi_kg_per_s);
  EXPECT_EQ(same.flow.N.psi_neg_kg_per_s_V, nominal.flow.N.psi_neg_kg_per_s_V);
}

TEST(BoxPerturbed, ShiftsEachLeakageCurveByItsOffsetAfterScaling) {
  const Model nominal = FlowModel();
  Perturbation p;
  p.phi_P = 1.1;
  p.phi_P_offset_kg_per_s = -3e-5;
  p.phi_N_offset_kg_per_s = 2e-5;
  const Model m = Perturbed(nominal, p);
  for (double p_bar : {1.0, 3.0, 7.0}) {
    EXPECT_NEAR(Evaluate(m.flow.P.phi_kg_per_s, p_bar),
                1.1 * Evaluate(nominal.flow.P.phi_kg_per_s, p_bar) - 3e-5, 1e-18);
    EXPECT_NEAR(Evaluate(m.flow.N.phi_kg_per_s, p_bar),
                Evaluate(nominal.flow.N.phi_kg_per_s, p_bar) + 2e-5, 1e-18);
  }
  EXPECT_EQ(m.flow.P.psi_pos_kg_per_s_V, nominal.flow.P.psi_pos_kg_per_s_V);
}

TEST(BoxPerturbed, ScalesMechanics) {
  const Model nominal = FlowModel();
  Perturbation p;
  p.mass = 1.5;
  p.viscous = 0.8;
  p.dry_friction = 0.1;
  const Model m = Perturbed(nominal, p);
  EXPECT_DOUBLE_EQ(m.mechanics.mass_kg, 1.5 * nominal.mechanics.mass_kg);
  EXPECT_DOUBLE_EQ(m.mechanics.viscous_N_s_per_m, 0.8 * nominal.mechanics.viscous_N_s_per_m);
  EXPECT_DOUBLE_EQ(m.mechanics.dry_friction_N, 0.1 * nominal.mechanics.dry_friction_N);
  EXPECT_EQ(m.mechanics.external_force_N, nominal.mechanics.external_force_N);
  EXPECT_EQ(m.geometry.area_P_m2, nominal.geometry.area_P_m2);
  EXPECT_EQ(m.supply_pressure_Pa, nominal.supply_pressure_Pa);
}

TEST(BoxPerturbed, ScalesEachFlowFunctionAtEveryPressure) {
  const Model nominal = FlowModel();
  Perturbation p;
  p.phi_P = 1.15;
  p.phi_N = 0.85;
  p.psi_P = 1.05;
  p.psi_N = 0.95;
  const Model m = Perturbed(nominal, p);
  for (double p_bar : {1.0, 2.5, 4.0, 7.0}) {
    const auto& P = m.flow.P;
    const auto& N = m.flow.N;
    EXPECT_NEAR(Evaluate(P.phi_kg_per_s, p_bar),
                1.15 * Evaluate(nominal.flow.P.phi_kg_per_s, p_bar),
                1e-18);
    EXPECT_NEAR(Evaluate(N.phi_kg_per_s, p_bar),
                0.85 * Evaluate(nominal.flow.N.phi_kg_per_s, p_bar),
                1e-18);
    EXPECT_NEAR(Evaluate(P.psi_pos_kg_per_s_V, p_bar),
                1.05 * Evaluate(nominal.flow.P.psi_pos_kg_per_s_V, p_bar),
                1e-18);
    EXPECT_NEAR(Evaluate(P.psi_neg_kg_per_s_V, p_bar),
                1.05 * Evaluate(nominal.flow.P.psi_neg_kg_per_s_V, p_bar),
                1e-18);
    EXPECT_NEAR(Evaluate(N.psi_pos_kg_per_s_V, p_bar),
                0.95 * Evaluate(nominal.flow.N.psi_pos_kg_per_s_V, p_bar),
                1e-18);
    EXPECT_NEAR(Evaluate(N.psi_neg_kg_per_s_V, p_bar),
                0.95 * Evaluate(nominal.flow.N.psi_neg_kg_per_s_V, p_bar),
                1e-18);
  }
}

}  // namespace
}  // namespace pneumo::model
