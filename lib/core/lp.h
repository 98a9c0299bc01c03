// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Linear programs in three unknowns, for the tight box (core/bounds.h):
// maximize c . x over a polyhedron {x : n_i . x <= d_i} in the world frame
// (millimetres), with hundreds of half-spaces at most. Every program lives
// inside the far box |x_j| <= kLpFar, so none is unbounded: a maximum on the
// far box's face means the half-spaces leave that direction open.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace mcv {

// The half-space n . x <= d (n need not be a unit vector).
struct HalfSpace {
  cv::Vec3d n;
  double d;
};

// The far box's half-width: 100 m.
constexpr double kLpFar = 1e5;

// max c . x over the planes and the far box, by the dual simplex method:
// from the far box's corner that maximizes c, the most violated plane is
// brought into the three-plane basis until none is violated. True with the
// optimal vertex in *x_out; false with *infeasible set when the planes have
// no common point inside the far box; false alone when the method cannot go
// on (a singular basis, or 400 pivots). Each pivot is a 3x3 solve and one
// pass over the planes: no allocation, no threads.
bool SolveLpDual(const std::vector<HalfSpace>& planes, const cv::Vec3d& c, cv::Vec3d* x_out,
                 bool* infeasible);

// The same program by cv::solveLP, over the planes and x_j >= -kLpFar only
// (the caller adds the far box's other faces as planes when it wants them).
// True with an optimum in *x_out; false with *infeasible set when the planes
// have no common point; false alone when cv::solveLP fails or finds the
// program unbounded.
bool SolveLpOpenCv(const std::vector<HalfSpace>& planes, const cv::Vec3d& c, cv::Vec3d* x_out,
                   bool* infeasible);

// A proven upper bound of c . x over the planes and the far box, whatever
// found the optimum x: a dual certificate y >= 0 on three of the planes
// nearest to active at x (sum y_i n_i = c + r) gives c . x <= sum y_i d_i +
// |r|_1 kLpFar for every feasible x (weak duality). *bound gets the least
// such bound among the triples of the ten planes nearest to active, pushed
// outward by a hair more than the arithmetic's rounding; it holds for any
// superset of the planes too. False, *bound unchanged, when no triple gives
// a certificate (fewer than three planes, or none with y >= 0): the far box
// counts only through r, so a program open in some direction wants the far
// box's faces among the planes.
bool CertifyLpBound(const std::vector<HalfSpace>& planes, const cv::Vec3d& c, const cv::Vec3d& x,
                    double* bound);

}  // namespace mcv
