// The regularised metric field; see regularised_metric_field.hpp.
#include "anisometric/regularised_metric_field.hpp"

namespace anisometric {

RegularisationReport regularise_metric_field(const TriangleMesh& mesh, MetricFieldResult& field,
                                             const MetricOptions& options, const RegularisationOptions& regularisation) {
  if (!regularisation.enabled()) return {};
  const RegularisationReport report =
      regularise_metric(mesh, field.metric, regularisation, {options.target_triangles, options.hmin, options.hmax});
  field.predicted_triangles = predicted_triangle_count(mesh, field.metric);
  return report;
}

MetricFieldResult build_regularised_metric_field(const TriangleMesh& mesh, const DerivativeField& derivatives,
                                                 const MetricOptions& options, const RegularisationOptions& regularisation) {
  MetricFieldResult field = build_metric_field(mesh, derivatives, options);
  regularise_metric_field(mesh, field, options, regularisation);
  return field;
}

}  // namespace anisometric
