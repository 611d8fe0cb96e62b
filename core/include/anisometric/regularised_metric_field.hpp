#pragma once
// The metric field of build_metric_field made realisable (thesis Part III: graded and/or
// quasi-acute, regularisation.hpp), then brought back to the requested triangle count, with
// its predicted count kept consistent: callers never patch the count by hand.
// Inputs: a mesh, the derivatives at its vertices (or an already built field), the metric
// options (target, hmin, hmax) and the regularisation strengths (0 = off). Throws
// std::invalid_argument on bad options (as build_metric_field and regularise_metric).
#include <vector>

#include "anisometric/derivative_field.hpp"
#include "anisometric/mesh.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/regularisation.hpp"

namespace anisometric {

// Regularises `field` (built on `mesh` for `options`) in place and rescales it to
// options.target_triangles within [1/hmax^2, 1/hmin^2]; field.predicted_triangles is the
// count of the result. Does nothing when `regularisation` is off.
RegularisationReport regularise_metric_field(const TriangleMesh& mesh, MetricFieldResult& field,
                                             const MetricOptions& options, const RegularisationOptions& regularisation);

// build_metric_field, then regularise_metric_field.
MetricFieldResult build_regularised_metric_field(const TriangleMesh& mesh, const DerivativeField& derivatives,
                                                 const MetricOptions& options, const RegularisationOptions& regularisation);

}  // namespace anisometric
