#pragma once
// Trig reduction of an expression in the joint angles (Mathematica's TrigReduce).

#include <ginac/ginac.h>

#include <vector>

namespace gendyn::sym {

// Rewrites `e`, fully expanded, as a sum of terms each carrying at most one sin or cos of an
// integer combination of `angles` (plus any constant offset): every product and power of sin/cos
// of the angles is multiplied out by the product-to-sum identities (sin a cos a -> sin(2a)/2,
// cos^2 a -> (1 + cos 2a)/2, ...), equal trig arguments are collected, arguments are made to start
// with a positive angle coefficient, and offsets that are multiples of pi/2 are absorbed (sin(x +
// pi/2) -> cos x). Everything else (parameters, velocities, accelerations, trig of constants) stays
// in the coefficients. This reproduces the source report's "algebraic simplification" stage, done
// there in Mathematica, which trades products of sines and cosines for extra multiple-angle trig
// calls and made the kernels slower; it exists for that comparison and is not an optimisation.
// Arguments of sin/cos that involve an angle must be linear in the angles with numeric
// coefficients (std::domain_error otherwise, also for a trig of an angle under a power that is
// not a positive integer).
GiNaC::ex trig_reduce(const GiNaC::ex& e, const std::vector<GiNaC::symbol>& angles);

}  // namespace gendyn::sym
