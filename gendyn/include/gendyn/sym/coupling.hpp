#pragma once
// Coupled (mimic) joints. The chain has nf joints; the kernels' coordinates are its independent
// ones (n), and a coupled joint moves as q_j = a q_k + b (plus further terms). The recursions run
// over all nf joints, and their results are projected onto the independent coordinates
// (τ = Gᵀ τ_f, M = Gᵀ M_f G, J = J_f G, with G = ∂q_f/∂q): the generalised forces on the
// independent coordinates, by virtual work.

#include <vector>

#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/quantities.hpp"

namespace gendyn::sym {

struct ChainCoordinates {
  Vec q, qd, qdd;                     // every chain joint's position, velocity, acceleration
  std::vector<std::vector<GiNaC::ex>> G;  // nf x n: ∂q_f/∂q
};

// The chain joints' motion in terms of the independent coordinates q, qd, qdd (one symbol each,
// in t.model().independent_joints() order).
ChainCoordinates chain_coordinates(SymbolTable& t, const std::vector<GiNaC::symbol>& q, const std::vector<GiNaC::symbol>& qd,
                                   const std::vector<GiNaC::symbol>& qdd);

// The full-chain results of d (M, V, G, F_wrench, F_base, tau, J, J_tool, J_frames) onto the
// independent coordinates: v = Gᵀ v_f, M = Gᵀ M_f G, J = J_f G.
void project(Derivation& d, const std::vector<std::vector<GiNaC::ex>>& G);

}  // namespace gendyn::sym
