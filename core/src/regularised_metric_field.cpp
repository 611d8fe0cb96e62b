#include "anisometric/regularised_metric_field.hpp"

namespace anisometric {

RegularisationReport regularise_metric_field(const TriangleMesh& mesh, MetricFieldResult& field,
                                             const MetricOptions& options, const MetricRegularisation& regularisation) {
  if (!regularisation.enabled()) return {};
  RegularisationOptions ro;
  ro.grading = regularisation.grading;
  ro.lipschitz = regularisation.lipschitz;
  ro.rounds = regularisation.rounds;
  ro.target_triangles = options.target_triangles;
  ro.hmin = options.hmin;
  ro.hmax = options.hmax;
  const RegularisationReport report = regularise_metric(mesh, field.metric, ro);
  field.predicted_triangles = predicted_triangle_count(mesh, field.metric);
  return report;
}

MetricFieldResult build_regularised_metric_field(const TriangleMesh& mesh, const DerivativeField& derivatives,
                                                 const MetricOptions& options, const MetricRegularisation& regularisation) {
  MetricFieldResult field = build_metric_field(mesh, derivatives, options);
  regularise_metric_field(mesh, field, options, regularisation);
  return field;
}

}  // namespace anisometric
