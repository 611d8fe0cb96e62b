#include "anisometric/adapt/loop/test_case.hpp"

#include <cmath>
#include <stdexcept>

#include "anisometric/jet.hpp"
#include "anisometric/reference_function.hpp"

namespace anisometric {

void TestCaseRegistry::add(TestCase c) {
  if (c.name.empty()) throw std::invalid_argument("test case without a name");
  if (find(c.name)) throw std::invalid_argument("test case '" + c.name + "' registered twice");
  cases_.push_back(std::move(c));
}

const TestCase* TestCaseRegistry::find(const std::string& name) const {
  for (const TestCase& c : cases_)
    if (c.name == name) return &c;
  return nullptr;
}

std::shared_ptr<const SmoothFunction> reference_function() { return thesis_reference_function(); }

namespace {
TestCaseRegistry make_registry() {
  TestCaseRegistry r;
  r.add({"reference", "thesis' reference: tanh((2x - sin 5y)/0.1) + x^3 + x y^2 on [-1,1]^2",
         [] { return Domain::rectangle(-1, 1, -1, 1); }, reference_function(), {}, {}});
  r.add({"reference-lshape", "the reference function on the L-shape [-1,1]^2 minus (0,1]^2",
         [] { return Domain::l_shape(); }, reference_function(), {}, {}});
  r.add({"layer", "a curved internal layer: tanh(50 (x^2 + y^2 - 0.5)) on [-1,1]^2",
         [] { return Domain::rectangle(-1, 1, -1, 1); },
         std::shared_ptr<const SmoothFunction>(make_analytic([](auto x, auto y) {
           using std::tanh;
           return tanh(50.0 * (x * x + y * y - 0.5));
         })),
         {}, {}});
  r.add({"quadratic", "the anisotropic quadratic x^2 + 100 y^2 on [0,1]^2 (constant Hessian)",
         [] { return Domain::rectangle(0, 1, 0, 1); },
         std::shared_ptr<const SmoothFunction>(make_analytic([](auto x, auto y) { return x * x + 100.0 * y * y; })),
         {}, {}});
  register_gallery_test_cases(r);
  register_pde_test_cases(r);
  return r;
}
}  // namespace

const TestCaseRegistry& test_cases() {
  static const TestCaseRegistry registry = make_registry();
  return registry;
}

}  // namespace anisometric
