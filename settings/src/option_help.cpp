// The help texts of the options whose defaults run_settings.cpp decides, written from the
// same constants (`defaults`), so that the help never disagrees with the behaviour.
#include <fmt/format.h>

#include "anisometric/settings/run_settings.hpp"

namespace anisometric {

namespace {

namespace d = defaults;

std::string alpha_help(Program p) {
  const char* what = "anisotropy limit: cond(h) <= alpha^2 (0: none; at most 1e6)";
  if (p == Program::Study)
    return fmt::format("{}; default {:g} for P1, none for P2: on more stretched P1 meshes the Galerkin L2 error "
                       "and the recovered Hessians of u_h degrade", what, d::study_alpha_p1);
  if (p == Program::Plugin)
    return fmt::format("{}; default {:g} for L2/Lp-P2, {:g} for P3, else none", what, d::plugin_alpha_lp_p2,
                       d::plugin_alpha_p3);
  return fmt::format("{}; default none", what);
}

std::string regularisation_help(Program p, bool lipschitz) {
  const std::string as = p == Program::Study ? "as `anisometric adapt`, " : "";
  if (!lipschitz)
    return fmt::format("grade the metric before remeshing (thesis Part III, eq. eqLipMult: d(H(z),H(z')) <= G d_H(z,z')), "
                       "then rescale to the count; 0: off (default: {}{:g}, or 0 where --lipschitz defaults on)",
                       as, d::grading);
  return fmt::format("quasi-acute size bound before remeshing (eq. eqLipAdd: |H^-1/2(z) - H^-1/2(z')| <= L |z - z'|), "
                     "then rescale to the count; 0: off (default: {}{:g} for --norm H1/W1p --degree 1 with alpha 0 or "
                     ">= {:g}, else 0; measurements: examples/regularisation_study.md). When > 0, --gradation and "
                     "--smoothing default to 0",
                     as, d::lipschitz_stretched, d::stretched_alpha_from);
}

std::string optimize_help(Program p) {
  if (p == Program::Study)
    return "optimise each final mesh (edge swaps, vertex moves) with the local models of the derivatives "
           "recovered from u_h plus the sliverness penalty (never the exact solution): on (default), off";
  return fmt::format("error-driven optimisation of the final mesh (edge swaps, vertex moves; objective: the local "
                     "interpolation errors of the exact function, or for PDE cases and --mesh of the recovered "
                     "derivatives' local models, plus the sliverness penalty): auto (default: on up to {:g} triangles), "
                     "on, off", d::optimize_auto_max);
}

}  // namespace

std::string option_help(Program p, std::string_view name) {
  const bool study = p == Program::Study;
  if (name == "alpha") return alpha_help(p);
  if (name == "grading") return regularisation_help(p, false);
  if (name == "lipschitz") return regularisation_help(p, true);
  if (name == "optimize") return optimize_help(p);
  if (name == "target")
    return fmt::format("number of triangles of the final mesh (met within --tolerance; 10..5e7; default {:g})", d::target);
  if (name == "iterations")
    return fmt::format("maximum number of passes{} (1..{}; default {})", study ? " per target" : ", stops early when the mesh settles",
                       study ? d::max_study_iterations : d::max_iterations, study ? d::study_iterations : d::iterations);
  if (name == "tolerance")
    return fmt::format("relative tolerance on the final triangle count, in (0, 1] (default {:g})",
                       study ? d::study_tolerance : d::tolerance);
  if (name == "retries")
    return fmt::format("extra remeshings of the last pass to meet the count (0..{}; default {})", d::max_retries, d::retries);
  if (name == "hmin")
    return fmt::format("smallest edge length, > 0 (default {:g}; adapt raises it to {:g} of the domain's diagonal, the "
                       "smallest edge BAMG realises, and says so)",
                       d::hmin, d::smallest_relative_size);
  if (name == "hmax") return "largest edge length, > 0 (default: the domain's size)";
  if (name == "gradation")
    return fmt::format("BAMG gradation (gmsh Mesh.SmoothRatio, ffbamg -ratio), >= 0; < 1.1 disables (default {:g} = off; "
                       "gmsh's own is {:g})", d::gradation, d::gmsh_gradation);
  if (name == "smoothing")
    return fmt::format("gmsh Mesh.Smoothing passes, 0..100 (default {}; gmsh's own is {})", d::smoothing, d::gmsh_smoothing);
  if (name == "diameter")
    return fmt::format("diameter constraint: triangles at most this many edges of the uniform mesh of the target count,\n"
                       "through the constrained optimum h_{{pi,delta}} (thesis eq. family2, Proposition family3); 0 = off "
                       "(default {:g}, chosen on the gallery, bench/gallery.py)", d::diameter);
  if (name == "patch")
    return fmt::format("on: each vertex's shape matrix is the intersection of those of its vertex patch, the m-th "
                       "derivative at the mesh's scale (thesis section secOptAniso3); off: its point value (default {})",
                       d::patch_supremum ? "on" : "off");
  if (name == "any-orientation")
    return fmt::format("--norm H1/W1p --degree 1: on: the shape 4|pi| |[pi]|, optimal for unit triangles of any "
                       "orientation (the anisotropy of the L^p shape); off: the thesis' 4[pi]^2 (eq. defMP1), optimal "
                       "only on triangles of bounded sliverness (default {}, chosen on the gallery, bench/gallery.py)",
                       d::any_orientation ? "on" : "off");
  if (name == "initial-resolution")
    return fmt::format("squares per side of the first background grid (0: auto; at most {})", d::max_initial_resolution);
  if (name == "background-refinement")
    return fmt::format("exact derivatives: the next pass' background is the mesh split 4^R times (0..{}; -1: auto, "
                       "1 below {:g} triangles, else 0)", d::max_background_refinement, d::refine_background_below);
  if (name == "quadrature")
    return study ? fmt::format("error quadrature: sub-triangles per side (1..{}; default {})", d::max_quadrature, d::quadrature)
                 : fmt::format("error quadrature: sub-triangles per side (1..{}; default {}; {} from {:g} triangles)",
                               d::max_quadrature, d::quadrature, d::quadrature_large, d::quadrature_large_from);
  if (name == "sliverness-weight") {
    const char* what = "optimiser objective per triangle: error + W * (mean error per triangle) * S(T)^2, S the sliverness";
    return study ? fmt::format("{} (0: the error alone; default {:g} for --norm H1/W1p --degree 1, {:g} for --norm H1/W1p "
                               "--degree 2 and for L2/Lp)", what, d::sliverness_w1p_p1, d::sliverness_other)
                 : fmt::format("{} (default {:g}: the error alone, for every metric; chosen on the gallery, "
                               "bench/gallery.py)", what, d::sliverness_adapt);
  }
  if (name == "hmax-factor")
    return fmt::format("largest edge = factor * sqrt(area / N), the uniform edge scale (0: domain size; default {:g})",
                       d::hmax_factor);
  return {};
}

}  // namespace anisometric
