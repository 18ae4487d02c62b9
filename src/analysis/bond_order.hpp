#pragma once
// Steinhardt bond-orientational order (Steinhardt, Nelson, Ronchetti 1983) and the ten Wolde -
// Ruiz-Montero - Frenkel (1996) solid-particle criterion, to flag crystal remnants.
#include <vector>

#include "core/box.hpp"
#include "core/vec.hpp"

namespace edbd::analysis {

struct BondOrder {
  double global_q6 = 0.0;          // Q6 from the bond-averaged q6m (FCC 0.5745, fluid ~ N_b^-1/2)
  double mean_local_q6 = 0.0;      // <q6(i)> over particles
  double solid_fraction = 0.0;     // particles with >= min_solid_bonds bonds of d6 > 0.7
  double random_q6 = 0.0;          // Q6 expected for random bond directions, sqrt(2 / bonds)
  std::vector<double> local_q6;    // q6(i)
};

// Bonds are pairs closer than `cutoff` (e.g. 1.4 sigma for the first shell). Positions folded.
BondOrder bond_order_q6(const std::vector<Vec3>& positions, const Box& box, double cutoff,
                        int min_solid_bonds = 7);

}  // namespace edbd::analysis
